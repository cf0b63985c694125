#include "geometry/polygon_clip.hpp"

#include <cmath>

namespace diefill::geometry {

// Why Sutherland-Hodgman gives the exact area even for a concave ring: each
// pass against a half-plane H replaces every stretch of the ring outside H by
// the straight chord along H's edge from where it leaves to where it comes
// back. Each stretch and its chord close a loop that lies outside H's
// interior, so winding around no point inside H; the clipped ring therefore
// winds around each point inside H as often as the ring did, and around no
// point outside H. Its shoelace area, the integral of that winding number, is
// the area of the ring's part in H. This holds for any closed ring, so the
// four passes of a box in turn give the area inside the box. The chords that
// overlap (a concave ring leaving and re-entering) are the zero-width bridges
// that make the result look odd when drawn, and add nothing to the area.

namespace {

// Where segment p-q crosses the line `axis` = c; on it exactly, so that
// neighbouring cells' clips meet without a sliver.
Vec2 crossing(const Vec2& p, const Vec2& q, int axis, double c) {
  const double t = (c - p[axis]) / (q[axis] - p[axis]);
  Vec2 r = p + t * (q - p);
  r[axis] = c;
  return r;
}

// The part of `ring` with coordinate `axis` >= c (keep_above) or <= c.
Ring clip_to_half_plane(const Ring& ring, int axis, double c, bool keep_above) {
  Ring out;
  const size_t n = ring.size();
  auto inside = [&](const Vec2& p) { return keep_above ? p[axis] >= c : p[axis] <= c; };
  for (size_t k = 0; k < n; ++k) {
    const Vec2& p = ring[k];
    const Vec2& q = ring[(k + 1) % n];
    const bool p_in = inside(p), q_in = inside(q);
    if (p_in != q_in) out.push_back(crossing(p, q, axis, c));
    if (q_in) out.push_back(q);
  }
  return out;
}

}  // namespace

double signed_area(const Ring& ring) {
  if (ring.size() < 3) return 0.0;
  // Products of offsets from the first corner: far from the origin, products of
  // the coordinates themselves would lose a small cell's area to cancellation.
  const Vec2& origin = ring.front();
  double twice = 0.0;
  for (size_t k = 1; k + 1 < ring.size(); ++k) {
    const Vec2 a = ring[k] - origin, b = ring[k + 1] - origin;
    twice += a.x() * b.y() - a.y() * b.x();
  }
  return 0.5 * twice;
}

Ring clip_to_band(const Ring& ring, int axis, double lo, double hi) {
  return clip_to_half_plane(clip_to_half_plane(ring, axis, lo, true), axis, hi, false);
}

Ring clip_to_box(const Ring& ring, const Box& box) {
  return clip_to_band(clip_to_band(ring, 0, box.min.x(), box.max.x()), 1, box.min.y(), box.max.y());
}

double area_in_box(const Ring& ring, const Box& box) {
  if (!(box.width() > 0.0 && box.height() > 0.0)) return 0.0;
  return std::abs(signed_area(clip_to_box(ring, box)));
}

}  // namespace diefill::geometry
