#include <cmath>
#include <cosmic/micro/overlap_derivatives.h>

namespace cosmic::micro {

namespace {

/// A forward-mode dual number: a value and its derivatives with respect to the six motion
/// parameters w. Trivial (no default initialization): the work arrays below are large.
struct D {
  double v;
  double g[6];
};

inline D constant(double v) {
  D r;
  r.v = v;
  for (double& x : r.g)
    x = 0.0;
  return r;
}

inline D operator+(const D& a, const D& b) {
  D r;
  r.v = a.v + b.v;
  for (int k = 0; k < 6; ++k)
    r.g[k] = a.g[k] + b.g[k];
  return r;
}
inline D operator-(const D& a, const D& b) {
  D r;
  r.v = a.v - b.v;
  for (int k = 0; k < 6; ++k)
    r.g[k] = a.g[k] - b.g[k];
  return r;
}
inline D operator-(const D& a) {
  D r;
  r.v = -a.v;
  for (int k = 0; k < 6; ++k)
    r.g[k] = -a.g[k];
  return r;
}
inline D operator*(const D& a, const D& b) {
  D r;
  r.v = a.v * b.v;
  for (int k = 0; k < 6; ++k)
    r.g[k] = a.g[k] * b.v + a.v * b.g[k];
  return r;
}
inline D operator*(double s, const D& a) {
  D r;
  r.v = s * a.v;
  for (int k = 0; k < 6; ++k)
    r.g[k] = s * a.g[k];
  return r;
}
inline D operator/(const D& a, const D& b) {
  D r;
  r.v = a.v / b.v;
  const double inv = 1.0 / b.v;
  for (int k = 0; k < 6; ++k)
    r.g[k] = (a.g[k] - r.v * b.g[k]) * inv;
  return r;
}
inline D sqrt(const D& a) {
  D r;
  r.v = std::sqrt(a.v);
  const double h = 0.5 / r.v;
  for (int k = 0; k < 6; ++k)
    r.g[k] = a.g[k] * h;
  return r;
}

struct DVec {
  D x, y;
};
inline DVec operator+(const DVec& a, const DVec& b) {
  return {a.x + b.x, a.y + b.y};
}
inline DVec operator-(const DVec& a, const DVec& b) {
  return {a.x - b.x, a.y - b.y};
}
inline DVec operator*(const D& s, const DVec& a) {
  return {s * a.x, s * a.y};
}
inline D dot(const DVec& a, const DVec& b) {
  return a.x * b.x + a.y * b.y;
}
inline D cross(const DVec& a, const DVec& b) {
  return a.x * b.y - a.y * b.x;
}
inline Vec2 value(const DVec& a) {
  return {a.x.v, a.y.v};
}

/// The vertex x of a polygon with centre c whose motion parameters start at w[offset].
DVec moving_point(const Vec2& x, const Vec2& c, int offset) {
  DVec r{constant(x.x()), constant(x.y())};
  r.x.g[offset] = 1.0;
  r.y.g[offset + 1] = 1.0;
  r.x.g[offset + 2] = -(x.y() - c.y()); // e3 x (x - c)
  r.y.g[offset + 2] = x.x() - c.x();
  return r;
}

/// A vertex of the polygon being clipped; `edge` and `crossing` as in overlap.cc.
struct DVertex {
  DVec x;
  int edge;
  bool crossing;
};

constexpr int max_vertices = 2 * max_polygon_vertices + 4;

/// Clips `in` by the line with signed distances s (inside: s <= 0), as overlap.cc does.
int clip(const DVertex* in, const D* s, int n, int line_label, DVertex* out) {
  int k = 0;
  for (int i = 0; i < n; ++i) {
    const int j = (i + 1 == n) ? 0 : i + 1;
    const bool in_i = s[i].v <= 0.0, in_j = s[j].v <= 0.0;
    if (in_i)
      out[k++] = in[i];
    if (in_i != in_j) {
      const D t = s[i] / (s[i] - s[j]);
      out[k++] = {in[i].x + t * (in[j].x - in[i].x), in_i ? line_label : in[i].edge,
                  in[i].edge >= 0};
    }
  }
  return k;
}

void store(const DVec& a, Vec2& value_out, Eigen::Matrix<double, 2, 6>& d) {
  value_out = value(a);
  for (int k = 0; k < 6; ++k) {
    d(0, k) = a.x.g[k];
    d(1, k) = a.y.g[k];
  }
}

} // namespace

bool convex_overlap_derivatives(PolygonView p, const Vec2& cp, PolygonView q, const Vec2& cq,
                                OverlapDerivatives& out) {
  DVertex buf_a[max_vertices], buf_b[max_vertices];
  DVertex* cur = buf_a;
  DVertex* nxt = buf_b;
  int n = p.n;
  for (int i = 0; i < n; ++i)
    cur[i] = {moving_point(p.v[i], cp, 0), i, false};
  DVec qv[max_polygon_vertices];
  for (int k = 0; k < q.n; ++k)
    qv[k] = moving_point(q.v[k], cq, 3);
  double sv[max_vertices];
  D s[max_vertices];
  for (int k = 0; k < q.n; ++k) {
    // Edge line k of q through qv[k] with the outward normal (e_y, -e_x), not normalized: the
    // cut points do not depend on its length. The values decide first whether it cuts.
    const Vec2 a = value(qv[k]);
    const Vec2 e = value(qv[k + 1 == q.n ? 0 : k + 1]) - a;
    const Vec2 nk(e.y(), -e.x());
    int outside = 0;
    for (int i = 0; i < n; ++i) {
      sv[i] = (value(cur[i].x) - a).dot(nk);
      outside += sv[i] > 0.0;
    }
    if (outside == n)
      return false; // separated by this edge line
    if (outside == 0)
      continue;
    const DVec ed = qv[k + 1 == q.n ? 0 : k + 1] - qv[k];
    const DVec nd{ed.y, -ed.x};
    for (int i = 0; i < n; ++i) {
      s[i] = dot(cur[i].x - qv[k], nd);
      s[i].v = sv[i]; // the same decisions as above, whatever the rounding
    }
    n = clip(cur, s, n, -(k + 1), nxt);
    std::swap(cur, nxt);
  }
  if (n < 3)
    return false;
  // Area and centroid about the first vertex; the crossings in order.
  const DVec o = cur[0].x;
  D a2 = constant(0.0);
  DVec c6{constant(0.0), constant(0.0)};
  int idx[max_vertices], nc = 0;
  for (int i = 0; i < n; ++i) {
    if (cur[i].crossing)
      idx[nc++] = i;
    if (i >= 1 && i + 1 < n) {
      const DVec u = cur[i].x - o, w = cur[i + 1].x - o;
      const D cr = cross(u, w);
      a2 = a2 + cr;
      c6 = c6 + cr * (u + w);
    }
  }
  if (!(a2.v > 0.0))
    return false;
  const D area = 0.5 * a2;
  const D inv3a2 = constant(1.0) / (3.0 * a2);
  const DVec centroid = o + inv3a2 * c6;
  // Chord and normal, oriented along the reference direction cq - cp.
  const DVec reference = moving_point(cq, cq, 3) - moving_point(cp, cp, 0);
  DVec normal;
  Overlap& v = out.value;
  v.crossings = nc;
  bool chord = nc >= 2;
  if (chord) {
    int ia = idx[0], ib = idx[1];
    if (nc > 2) {
      double best = -1.0;
      for (int i = 0; i < nc; ++i)
        for (int j = i + 1; j < nc; ++j) {
          const double d2 = (value(cur[idx[i]].x) - value(cur[idx[j]].x)).squaredNorm();
          if (d2 > best) {
            best = d2;
            ia = idx[i];
            ib = idx[j];
          }
        }
    }
    const DVec c = cur[ib].x - cur[ia].x;
    const D length = sqrt(dot(c, c));
    v.chord_a = value(cur[ia].x);
    v.chord_b = value(cur[ib].x);
    v.chord_length = length.v;
    chord = length.v > 0.0;
    if (chord) {
      const D inv = constant(1.0) / length;
      normal = {-(inv * c.y), inv * c.x}; // e3 x chord / |chord|
      if (normal.x.v * reference.x.v + normal.y.v * reference.y.v < 0.0)
        normal = {-normal.x, -normal.y};
    }
  }
  if (!chord) { // one polygon inside the other, or a zero chord: the reference direction
    const D inv = constant(1.0) / sqrt(dot(reference, reference));
    normal = inv * reference;
    if (nc < 2) {
      v.chord_a = v.chord_b = value(centroid);
      v.chord_length = 0.0;
    }
  }
  v.area = area.v;
  for (int k = 0; k < 6; ++k)
    out.area(0, k) = area.g[k];
  store(centroid, v.centroid, out.centroid);
  store(normal, v.normal, out.normal);
  return true;
}

} // namespace cosmic::micro
