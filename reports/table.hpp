// reports/table.hpp — a report table built once and written twice: as a
// Markdown table (for a bug tracker) and as an HTML table (the report's
// page). Each cell says what it holds, not how it is drawn, so that the two
// formats cannot drift apart.
#pragma once

#include <string>
#include <vector>

namespace graze::report_table {

struct Cell {
  enum class Kind {
    number,  // a figure: right-aligned
    name,    // a routine, generator or finding id: `code` in Markdown, left-aligned
    text,    // words: left-aligned
  };
  std::string text;
  Kind kind = Kind::number;
  std::string note;  // a qualifier after the value ("(built-in)"): grey in HTML
  std::string link;  // an anchor of the page the HTML links the value to
  bool bad = false;  // the HTML marks this cell (a misclassification)
};
inline Cell number(std::string s) { return {std::move(s), Cell::Kind::number, {}, {}, false}; }
inline Cell name(std::string s) { return {std::move(s), Cell::Kind::name, {}, {}, false}; }
inline Cell text(std::string s) { return {std::move(s), Cell::Kind::text, {}, {}, false}; }

struct Row {
  std::vector<Cell> cells;
  enum class Mark { none, bad, good } mark = Mark::none;
};

struct Table {
  std::vector<std::string> head;
  std::vector<std::string> head_title;  // optional hover text per heading (HTML)
  std::vector<Row> rows;
};

// Every text escaped for its format: '|', '`' and line breaks blanked in
// Markdown; < > & " ' as entities in HTML.
std::string markdown(const Table& t);
std::string html(const Table& t);

std::string md_cell(const std::string& s);
std::string html_escape(const std::string& s);

}  // namespace graze::report_table
