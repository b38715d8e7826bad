// plugins/js/lib/rings.mjs — what the point-in-polygon adapters do alike:
// close a ring as GeoJSON asks, and give a library that takes one ring the
// outer ring and its holes the way its users do. Adapter code, not measured
// code: no arithmetic on coordinates.

// The ring with its first vertex repeated at its end (GeoJSON's linear ring).
export function closed(ring) {
  return ring.length && ring[0] !== ring[ring.length - 1] ? [...ring, ring[0]] : ring;
}

// The even-odd answer over every ring from a one-ring test: the parity of
// the rings that hold the point (for an outer ring and holes inside it,
// "in the outer ring and in no hole", what a user of a one-ring library
// writes; for rings that cross, the even-odd rule itself).
export function evenOdd(rings, inside) {
  let parity = false;
  for (const ring of rings) if (inside(ring)) parity = !parity;
  return parity;
}

// The same from a three-valued one-ring test, onRing(ring) -> 'inside' |
// 'outside' | 'boundary': on any ring's boundary is on the polygon's.
export function evenOddOrBoundary(rings, onRing, boundary) {
  let parity = false;
  for (const ring of rings) {
    const where = onRing(ring);
    if (where === 'boundary') return boundary;
    if (where === 'inside') parity = !parity;
  }
  return parity;
}
