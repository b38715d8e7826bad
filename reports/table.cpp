// reports/table.cpp — a report table written as Markdown and as HTML
// (reports/table.hpp).
#include "reports/table.hpp"

namespace graze::report_table {

std::string md_cell(const std::string& s) {
  std::string o;
  for (char c : s) o += (c == '|' || c == '`' || c == '\n' || c == '\r') ? ' ' : c;
  return o;
}

std::string html_escape(const std::string& s) {
  std::string o;
  for (char c : s) {
    switch (c) {
      case '<': o += "&lt;"; break;
      case '>': o += "&gt;"; break;
      case '&': o += "&amp;"; break;
      case '"': o += "&quot;"; break;
      case '\'': o += "&#39;"; break;  // attributes here are single-quoted
      default: o += c;
    }
  }
  return o;
}

std::string markdown(const Table& t) {
  std::string o = "|";
  for (const auto& h : t.head) o += " " + md_cell(h) + " |";
  o += "\n|";
  for (std::size_t i = 0; i < t.head.size(); ++i) o += "---|";
  o += "\n";
  for (const auto& r : t.rows) {
    o += "|";
    for (const auto& c : r.cells) {
      o += " ";
      o += c.kind == Cell::Kind::name && !c.text.empty() ? "`" + md_cell(c.text) + "`" : md_cell(c.text);
      if (!c.note.empty()) o += " " + md_cell(c.note);
      o += " |";
    }
    o += "\n";
  }
  return o;
}

std::string html(const Table& t) {
  std::string o = "<table><tr>";
  for (std::size_t i = 0; i < t.head.size(); ++i) {
    o += "<th";
    if (i < t.head_title.size() && !t.head_title[i].empty()) o += " title='" + html_escape(t.head_title[i]) + "'";
    o += ">" + html_escape(t.head[i]) + "</th>";
  }
  o += "</tr>\n";
  for (const auto& r : t.rows) {
    o += r.mark == Row::Mark::bad ? "<tr class='bad'>" : r.mark == Row::Mark::good ? "<tr class='good'>" : "<tr>";
    for (const auto& c : r.cells) {
      const bool left = c.kind != Cell::Kind::number;
      o += left && c.bad ? "<td class='l bad'>" : left ? "<td class='l'>" : c.bad ? "<td class='bad'>" : "<td>";
      const std::string v = html_escape(c.text);
      o += c.link.empty() ? v : "<a href='#" + html_escape(c.link) + "'>" + v + "</a>";
      if (!c.note.empty()) o += " <span class='note'>" + html_escape(c.note) + "</span>";
      o += "</td>";
    }
    o += "</tr>\n";
  }
  o += "</table>\n";
  return o;
}

}  // namespace graze::report_table
