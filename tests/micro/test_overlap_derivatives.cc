// The differentiated overlap kernel (overlap_derivatives.h): its values equal those of the plain
// kernel, and its derivatives equal central finite differences of the plain kernel under rigid
// motions of either polygon, on random convex pairs.
#include "overlap_reference.h"

#include <cosmic/micro/overlap_derivatives.h>

using namespace cosmic::test::overlap;

namespace {

/// p moved rigidly: translated by t and turned by a about c.
Poly moved(const Poly& p, const Vec2& c, const Vec2& t, double a) {
  Poly out;
  for (const Vec2& v : p)
    out.push_back(c + t + rotate(v - c, std::cos(a), std::sin(a)));
  return out;
}

/// (area, centroid, normal) of the plain kernel for the motion w of (p, q).
bool plain(const Poly& p, const Vec2& cp, const Poly& q, const Vec2& cq,
           const Eigen::Matrix<double, 6, 1>& w, Eigen::Matrix<double, 5, 1>& out) {
  const Poly pm = moved(p, cp, w.segment<2>(0), w(2));
  const Poly qm = moved(q, cq, w.segment<2>(3), w(5));
  Overlap o;
  const Vec2 ref = (cq + w.segment<2>(3)) - (cp + w.segment<2>(0));
  if (!convex_overlap(view(pm), view(qm), ref, o))
    return false;
  out << o.area, o.centroid, o.normal;
  return true;
}

} // namespace

TEST(OverlapDerivatives, ValuesEqualThePlainKernel) {
  Rng rng(11);
  int overlapping = 0;
  for (int t = 0; t < 2000; ++t) {
    const double r1 = rng.uniform(0.5, 2.0), r2 = rng.uniform(0.5, 2.0);
    const Poly p = random_convex(rng, Vec2(0, 0), r1);
    const Poly q = random_convex(rng, rng.uniform(0.0, 1.1) * (r1 + r2) * rng.unit(), r2);
    const Vec2 cp = centroid(view(p)), cq = centroid(view(q));
    Overlap o;
    OverlapDerivatives d;
    const bool a = convex_overlap(view(p), view(q), cq - cp, o);
    const bool b = convex_overlap_derivatives(view(p), cp, view(q), cq, d);
    ASSERT_EQ(a, b) << "pair " << t;
    if (!a)
      continue;
    ++overlapping;
    const double L = std::sqrt(std::min(signed_area(view(p)), signed_area(view(q))));
    EXPECT_NEAR(d.value.area, o.area, 1e-12 * L * L) << t;
    EXPECT_LT((d.value.centroid - o.centroid).norm(), 1e-9 * L) << t;
    EXPECT_LT((d.value.normal - o.normal).norm(), 1e-9) << t;
    EXPECT_NEAR(d.value.chord_length, o.chord_length, 1e-9 * L) << t;
    EXPECT_EQ(d.value.crossings, o.crossings) << t;
  }
  EXPECT_GT(overlapping, 1000);
}

TEST(OverlapDerivatives, DerivativesEqualCentralDifferences) {
  Rng rng(12);
  int checked = 0, skipped = 0;
  double worst = 0;
  for (int t = 0; t < 1500; ++t) {
    const double r1 = rng.uniform(0.5, 2.0), r2 = rng.uniform(0.5, 2.0);
    const Poly p = random_convex(rng, Vec2(0, 0), r1);
    const Poly q = random_convex(rng, rng.uniform(0.3, 1.0) * (r1 + r2) * rng.unit(), r2);
    const Vec2 cp = centroid(view(p)), cq = centroid(view(q));
    OverlapDerivatives d;
    if (!convex_overlap_derivatives(view(p), cp, view(q), cq, d))
      continue;
    const double L = std::sqrt(std::min(signed_area(view(p)), signed_area(view(q))));
    if (d.value.area < 1e-4 * L * L || d.value.crossings != 2)
      continue; // slivers and nested polygons: ill-conditioned differences
    Eigen::Matrix<double, 5, 6> J;
    J << d.area, d.centroid, d.normal;
    bool smooth = true;
    Eigen::Matrix<double, 5, 6> fd;
    for (int c = 0; c < 6 && smooth; ++c) {
      // Steps in length units: rotations by h / L.
      const double h = 1e-6 * L, step = c % 3 == 2 ? h / L : h;
      Eigen::Matrix<double, 6, 1> w = Eigen::Matrix<double, 6, 1>::Zero();
      Eigen::Matrix<double, 5, 1> fp, fm, f0;
      w(c) = step;
      smooth &= plain(p, cp, q, cq, w, fp);
      w(c) = -step;
      smooth &= plain(p, cp, q, cq, w, fm);
      w(c) = 0;
      smooth &= plain(p, cp, q, cq, w, f0);
      if (!smooth)
        break;
      // A vertex crossing an edge line within the step: the one-sided differences disagree.
      const Eigen::Matrix<double, 5, 1> forward = (fp - f0) / step, backward = (f0 - fm) / step;
      if ((forward - backward).norm() > 1e-3 * (forward.norm() + L))
        smooth = false;
      fd.col(c) = (fp - fm) / (2 * step);
    }
    if (!smooth) {
      ++skipped;
      continue;
    }
    ++checked;
    // Columns scaled to length units (rotation columns times L); rows: area / L, centroid, L n.
    Eigen::Matrix<double, 5, 6> e = J - fd;
    e.row(0) /= L;
    e.bottomRows<2>() *= L;
    e.col(2) *= L;
    e.col(5) *= L;
    const double err = e.cwiseAbs().maxCoeff();
    worst = std::max(worst, err);
    EXPECT_LT(err, 1e-6) << "pair " << t << "\nanalytic\n" << J << "\ndifferences\n" << fd;
  }
  EXPECT_GT(checked, 500);
  EXPECT_LT(skipped, checked / 10);
  std::printf("overlap derivatives: %d pairs checked (%d near a topology change skipped), worst "
              "scaled error %.2e\n",
              checked, skipped, worst);
}

TEST(OverlapDerivatives, RigidMotionOfBothChangesOnlyThePlacement) {
  // Moving both polygons together: the area is unchanged, the centroid moves with them, the
  // normal turns with them.
  Rng rng(13);
  for (int t = 0, n = 0; n < 200 && t < 2000; ++t) {
    const Poly p = random_convex(rng, Vec2(0, 0), 1.0);
    const Poly q = random_convex(rng, 0.8 * rng.unit(), 1.0);
    const Vec2 cp = centroid(view(p)), cq = centroid(view(q));
    OverlapDerivatives d;
    if (!convex_overlap_derivatives(view(p), cp, view(q), cq, d))
      continue;
    ++n;
    // Translation along x of both: columns 0 + 3.
    EXPECT_NEAR(d.area(0) + d.area(3), 0.0, 1e-10);
    EXPECT_LT((d.centroid.col(0) + d.centroid.col(3) - Vec2(1, 0)).norm(), 1e-10);
    EXPECT_LT((d.normal.col(0) + d.normal.col(3)).norm(), 1e-10);
    // Rotation of both about cp: q also translates by e3 x (cq - cp).
    const Vec2 s = perp(cq - cp);
    const Eigen::Matrix<double, 6, 1> w =
        (Eigen::Matrix<double, 6, 1>() << 0, 0, 1, s, 1).finished();
    EXPECT_NEAR(d.area * w, 0.0, 1e-10);
    EXPECT_LT((d.centroid * w - perp(d.value.centroid - cp)).norm(), 1e-10);
    EXPECT_LT((d.normal * w - perp(d.value.normal)).norm(), 1e-10);
  }
}
