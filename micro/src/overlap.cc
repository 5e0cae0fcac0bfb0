#include <algorithm>
#include <cmath>
#include <cosmic/micro/overlap.h>

namespace cosmic::micro {

namespace {

/// One vertex of the polygon being clipped. `edge` labels the edge that starts at it:
/// >= 0 an edge of the first polygon (its index), < 0 a clip line. `crossing` marks the points
/// where the two boundaries cross.
struct ClipVertex {
  Vec2 x;
  int edge;
  bool crossing;
};

constexpr int max_clip_vertices = 2 * max_polygon_vertices + 4;

/// Clips `in` (n vertices, signed distances s to the line, inside is s <= 0) into `out`.
int clip(const ClipVertex* in, const double* s, int n, int line_label, ClipVertex* out) {
  int k = 0;
  for (int i = 0; i < n; ++i) {
    const int j = (i + 1 == n) ? 0 : i + 1;
    const bool in_i = s[i] <= 0.0, in_j = s[j] <= 0.0;
    if (in_i)
      out[k++] = in[i];
    if (in_i != in_j) {
      const double t = s[i] / (s[i] - s[j]);
      const Vec2 x = in[i].x + t * (in[j].x - in[i].x);
      const bool crossing = in[i].edge >= 0; // an edge of p cut by a line of q
      out[k++] = {x, in_i ? line_label : in[i].edge, crossing};
    }
  }
  return k;
}

/// The same for the first cut, straight from the polygon's vertices (vertex i starts edge i).
int clip_polygon(const Vec2* v, const double* s, int n, int line_label, ClipVertex* out) {
  int k = 0;
  for (int i = 0; i < n; ++i) {
    const int j = (i + 1 == n) ? 0 : i + 1;
    const bool in_i = s[i] <= 0.0, in_j = s[j] <= 0.0;
    if (in_i)
      out[k++] = {v[i], i, false};
    if (in_i != in_j) {
      const double t = s[i] / (s[i] - s[j]);
      out[k++] = {v[i] + t * (v[j] - v[i]), in_i ? line_label : i, true};
    }
  }
  return k;
}

/// Clips p by the edge lines of q that cut it. Returns the vertex count of p ∩ q (0 if empty).
/// `result` points to one of the two buffers afterwards.
///
/// p ∩ q is p clipped by every edge line of q, in any order; a line that leaves the current
/// polygon whole changes nothing and is skipped. p's bounding circle settles most lines with
/// one dot product: entirely inside the edge's half-plane (never clips) or entirely outside
/// (separated). The others are taken deepest first, by the distance of p's centre beyond the
/// line: the first cut leaves the overlap sliver, against which the rest are cheap to test.
int clip_polygons(const ConvexShape& p, const ConvexShape& q, ClipVertex* buf_a, ClipVertex* buf_b,
                  ClipVertex*& result) {
  double s[max_clip_vertices];
  int line[max_polygon_vertices];
  double depth[max_polygon_vertices];
  int n_lines = 0;
  for (int k = 0; k < q.n; ++k) {
    const double dc = (p.centre - q.v[k]).dot(q.normal[k]);
    if (dc <= -p.radius)
      continue;
    if (dc > p.radius)
      return 0;
    int c = n_lines++;
    for (; c > 0 && depth[c - 1] < dc; --c) {
      line[c] = line[c - 1];
      depth[c] = depth[c - 1];
    }
    line[c] = k;
    depth[c] = dc;
  }
  // Until the first cut the polygon is p itself, read in place.
  int n = p.n;
  ClipVertex* cur = nullptr;
  ClipVertex* nxt = buf_a;
  for (int c = 0; c < n_lines; ++c) {
    const int k = line[c];
    const Vec2& a = q.v[k];
    const Vec2& nk = q.normal[k];
    int out = 0;
    for (int i = 0; i < n; ++i) {
      s[i] = ((cur ? cur[i].x : p.v[i]) - a).dot(nk);
      out += s[i] > 0.0;
    }
    if (out == n)
      return 0; // the polygon lies beyond this edge line: separated
    if (out == 0)
      continue; // nothing beyond this line (any more)
    n = cur ? clip(cur, s, n, -(k + 1), nxt) : clip_polygon(p.v, s, n, -(k + 1), nxt);
    cur = nxt;
    nxt = cur == buf_a ? buf_b : buf_a;
  }
  if (!cur) { // no line cuts p: p lies inside q
    for (int i = 0; i < p.n; ++i)
      buf_a[i] = {p.v[i], i, false};
    cur = buf_a;
  }
  result = cur;
  return n;
}

/// A ConvexShape for a bare polygon view, with normals computed into `normal`.
ConvexShape shape_of(PolygonView p, Vec2* normal) {
  edge_normals(p, normal);
  Vec2 c(0, 0);
  for (int i = 0; i < p.n; ++i)
    c += p.v[i];
  c /= p.n;
  return {p.v, normal, p.n, c, circumradius(p, c) * (1.0 + 1e-12)};
}

/// Area and centroid of the clipped polygon (about its first vertex, for precision) and the
/// indices of its crossing vertices (idx, nc), in one pass.
void area_centroid_crossings(const ClipVertex* v, int n, double& area, Vec2& c, int* idx, int& nc) {
  const Vec2 o = v[0].x;
  double a2 = 0.0;
  Vec2 s(0, 0);
  nc = 0;
  idx[nc] = 0;
  nc += v[0].crossing;
  for (int i = 1; i < n; ++i) {
    idx[nc] = i;
    nc += v[i].crossing;
    if (i + 1 < n) {
      const Vec2 a = v[i].x - o, b = v[i + 1].x - o;
      const double w = cross(a, b);
      a2 += w;
      s += w * (a + b);
    }
  }
  area = 0.5 * a2;
  c = a2 > 0.0 ? Vec2(o + s / (3.0 * a2)) : o;
}

/// Chord from the crossing points v[idx[0..nc)], normal perpendicular to it, oriented along
/// `reference`.
void chord_and_normal(const ClipVertex* v, const int* idx, int nc, const Vec2& reference,
                      Overlap& out) {
  out.crossings = nc;
  if (nc < 2) {
    // One polygon inside the other (or touching at a vertex): no chord, use the reference.
    out.chord_a = out.chord_b = out.centroid;
    out.chord_length = 0.0;
    out.normal = reference.normalized();
    return;
  }
  int ia = idx[0], ib = idx[1];
  if (nc > 2) {
    double best = -1.0;
    for (int a = 0; a < nc; ++a)
      for (int b = a + 1; b < nc; ++b) {
        const double d = (v[idx[a]].x - v[idx[b]].x).squaredNorm();
        if (d > best) {
          best = d;
          ia = idx[a];
          ib = idx[b];
        }
      }
  }
  out.chord_a = v[ia].x;
  out.chord_b = v[ib].x;
  const Vec2 chord = out.chord_b - out.chord_a;
  out.chord_length = chord.norm();
  if (out.chord_length == 0.0) {
    out.normal = reference.normalized();
    return;
  }
  Vec2 nrm = perp(chord) / out.chord_length;
  if (nrm.dot(reference) < 0.0)
    nrm = -nrm;
  out.normal = nrm;
}

} // namespace

void edge_normals(PolygonView p, Vec2* normal) {
  for (int k = 0; k < p.n; ++k) {
    const Vec2 e = p.v[k + 1 == p.n ? 0 : k + 1] - p.v[k];
    normal[k] = Vec2(e.y(), -e.x()) / e.norm();
  }
}

bool convex_overlap(PolygonView p, PolygonView q, const Vec2& reference_direction, Overlap& out) {
  Vec2 np[max_polygon_vertices], nq[max_polygon_vertices];
  return convex_overlap(shape_of(p, np), shape_of(q, nq), reference_direction, out);
}

bool convex_overlap(const ConvexShape& p, const ConvexShape& q, const Vec2& reference_direction,
                    Overlap& out) {
  ClipVertex buf_a[max_clip_vertices], buf_b[max_clip_vertices];
  ClipVertex* v = nullptr;
  const int n = clip_polygons(p, q, buf_a, buf_b, v);
  if (n < 3)
    return false;
  int idx[max_clip_vertices], nc;
  area_centroid_crossings(v, n, out.area, out.centroid, idx, nc);
  if (!(out.area > 0.0))
    return false;
  chord_and_normal(v, idx, nc, reference_direction, out);
  return true;
}

int convex_overlap_polygon(PolygonView p, PolygonView q, Vec2* out_vertices) {
  ClipVertex buf_a[max_clip_vertices], buf_b[max_clip_vertices];
  ClipVertex* v = nullptr;
  Vec2 np[max_polygon_vertices], nq[max_polygon_vertices];
  const int n = clip_polygons(shape_of(p, np), shape_of(q, nq), buf_a, buf_b, v);
  if (n < 3)
    return 0;
  // Same criterion as convex_overlap: no positive area, no overlap (a vertex touching a vertex
  // or an edge used to come out as a degenerate polygon of repeated points).
  double area;
  Vec2 c;
  int idx[max_clip_vertices], nc;
  area_centroid_crossings(v, n, area, c, idx, nc);
  if (!(area > 0.0))
    return 0;
  // A vertex of one polygon lying on the other's boundary is emitted twice by the clip (up to
  // round-off of the unit normals); drop such repeats so that the result is a proper polygon.
  double extent2 = 0.0;
  for (int i = 1; i < n; ++i)
    extent2 = std::max(extent2, (v[i].x - v[0].x).squaredNorm());
  const double tol2 = 1e-24 * extent2; // (1e-12 of the size)^2
  int k = 0;
  for (int i = 0; i < n; ++i)
    if (k == 0 || (v[i].x - out_vertices[k - 1]).squaredNorm() > tol2)
      out_vertices[k++] = v[i].x;
  while (k > 1 && (out_vertices[k - 1] - out_vertices[0]).squaredNorm() <= tol2)
    --k;
  return k >= 3 ? k : 0;
}

bool halfplane_overlap(PolygonView p, const Vec2& point, const Vec2& inward_normal, Overlap& out) {
  // The solid is s < 0 with s = (x - point) . inward_normal; clip p to it.
  ClipVertex in[max_polygon_vertices], res[max_clip_vertices];
  double s[max_polygon_vertices];
  bool any_in = false;
  for (int i = 0; i < p.n; ++i) {
    in[i] = {p.v[i], i, false};
    s[i] = (p.v[i] - point).dot(inward_normal);
    any_in |= s[i] < 0.0;
  }
  if (!any_in)
    return false;
  const int n = clip(in, s, p.n, -1, res);
  if (n < 3)
    return false;
  int idx[max_clip_vertices], nc;
  area_centroid_crossings(res, n, out.area, out.centroid, idx, nc);
  if (!(out.area > 0.0))
    return false;
  const Vec2 wall_out = -inward_normal;
  chord_and_normal(res, idx, nc, wall_out, out);
  // The chord lies on the wall line, so its normal is the wall normal up to round-off; use the
  // exact one.
  out.normal = wall_out.normalized();
  return true;
}

} // namespace cosmic::micro
