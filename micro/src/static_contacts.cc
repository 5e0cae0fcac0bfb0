#include <algorithm>
#include <cmath>
#include <cosmic/micro/overlap.h>
#include <cosmic/micro/overlap_derivatives.h>
#include <cosmic/micro/periodic_cell.h>
#include <cosmic/micro/static_contacts.h>
#include <stdexcept>

namespace cosmic::micro {

StaticContacts::StaticContacts(const Sample& s) : law_(s.parameters().contact.normal) {
  if (s.parameters().walls)
    throw std::invalid_argument("StaticContacts: a sample with walls is not supported");
  if (s.parameters().contact.tangential.enabled)
    throw std::invalid_argument(
        "StaticContacts: the tangential contact law has a history; only the normal law is static");
  for (int g = 0; g < s.size(); ++g)
    add_grain(s.body_polygon(g), s.radius(g), s.bounding_radius(g), s.area(g));
}

void StaticContacts::add_grain(PolygonView body, double radius, double bounding, double area) {
  body_.insert(body_.end(), body.v, body.v + body.n);
  body_normal_.resize(body_.size());
  edge_normals(body, body_normal_.data() + offset_.back());
  offset_.push_back(static_cast<int>(body_.size()));
  radius_.push_back(radius);
  bounding_.push_back(bounding);
  area_.push_back(area);
  world_.resize(body_.size());
  world_normal_.resize(body_.size());
  order_.resize(radius_.size());
}

Eigen::VectorXd StaticContacts::configuration(const Sample& s) const {
  if (periodic_ || s.size() != grains())
    throw std::invalid_argument("StaticContacts::configuration: another sample");
  Eigen::VectorXd q(dofs());
  for (int g = 0; g < grains(); ++g) {
    q(3 * g) = s.position(g).x();
    q(3 * g + 1) = s.position(g).y();
    q(3 * g + 2) = s.rotation(g);
  }
  return q;
}

StaticContacts::StaticContacts(const PeriodicCell& cell)
    : law_(cell.parameters().contact.normal), periodic_(true), h0_(cell.reference_periods()) {
  if (cell.parameters().contact.tangential.enabled)
    throw std::invalid_argument(
        "StaticContacts: the tangential contact law has a history; only the normal law is static");
  for (int g = 0; g < cell.size(); ++g) {
    const std::vector<Vec2>& b = cell.body(g);
    add_grain({b.data(), static_cast<int>(b.size())}, cell.radius(g), cell.bounding_radius(g),
              M_PI * cell.radius(g) * cell.radius(g)); // the equal-area radius's area
  }
}

Eigen::VectorXd StaticContacts::configuration(const PeriodicCell& cell) const {
  if (!periodic_ || cell.size() != grains())
    throw std::invalid_argument("StaticContacts::configuration: another cell");
  Eigen::VectorXd q(dofs());
  for (int g = 0; g < grains(); ++g) {
    q(3 * g) = cell.position(g).x();
    q(3 * g + 1) = cell.position(g).y();
    q(3 * g + 2) = cell.rotation(g);
  }
  const Eigen::Matrix2d F = Eigen::Matrix2d::Identity() + cell.strain();
  q.tail<4>() << F(0, 0), F(0, 1), F(1, 0), F(1, 1);
  return q;
}

namespace {

/// d(a x b) for a, b with derivative rows da, db (2 x 6 each): a 1 x 6 row.
Eigen::Matrix<double, 1, 6> d_cross(const Vec2& a, const Eigen::Matrix<double, 2, 6>& da,
                                    const Vec2& b, const Eigen::Matrix<double, 2, 6>& db) {
  return b.y() * da.row(0) - b.x() * da.row(1) + a.x() * db.row(1) - a.y() * db.row(0);
}

} // namespace

void StaticContacts::evaluate(const Eigen::VectorXd& q, bool jacobian,
                              StaticContactState& out) const {
  const int n = grains();
  for (int g = 0; g < n; ++g) {
    const Vec2 x(q(3 * g), q(3 * g + 1));
    const double c = std::cos(q(3 * g + 2)), s = std::sin(q(3 * g + 2));
    for (int k = offset_[g]; k < offset_[g + 1]; ++k) {
      world_[k] = x + rotate(body_[k], c, s);
      world_normal_[k] = rotate(body_normal_[k], c, s);
    }
  }
  out.resultant.setZero(dofs());
  out.contacts.clear();
  out.contact_count.assign(n, 0);
  out.max_overlap_ratio = 0;
  double sum_force = 0;
  if (periodic_) {
    Eigen::Matrix2d F;
    F << q(3 * n), q(3 * n + 1), q(3 * n + 2), q(3 * n + 3);
    const Eigen::Matrix2d h = F * h0_, h_inv = h.inverse();
    // Every pair with the image nearest in fractional coordinates and its eight neighbours (as
    // PeriodicCell's pair search: they hold every image that can touch in a cell more than
    // (2 R_max) / 1.5 wide across each period).
    for (int i = 0; i < n; ++i)
      for (int j = i + 1; j < n; ++j) {
        const Vec2 d(q(3 * j) - q(3 * i), q(3 * j + 1) - q(3 * i + 1));
        const Vec2 f = h_inv * d;
        const Vec2 n0(-std::round(f.x()), -std::round(f.y()));
        const double rr = bounding_[i] + bounding_[j];
        for (int a = -1; a <= 1; ++a)
          for (int b = -1; b <= 1; ++b) {
            const Vec2 m = n0 + Vec2(a, b);
            if ((d + h * m).squaredNorm() < rr * rr)
              evaluate_pair(q, i, j, h0_ * m, F, jacobian, out, sum_force);
          }
      }
  } else {
    // Sweep along x over the bounding circles.
    for (int g = 0; g < n; ++g)
      order_[g] = g;
    std::sort(order_.begin(), order_.end(), [&](int a, int b) {
      const double la = q(3 * a) - bounding_[a], lb = q(3 * b) - bounding_[b];
      return la != lb ? la < lb : a < b;
    });
    const Eigen::Matrix2d I = Eigen::Matrix2d::Identity();
    for (int a = 0; a < n; ++a) {
      const int ga = order_[a];
      const double right = q(3 * ga) + bounding_[ga];
      for (int b = a + 1; b < n; ++b) {
        const int gb = order_[b];
        if (q(3 * gb) - bounding_[gb] > right)
          break;
        const int i = std::min(ga, gb), j = std::max(ga, gb);
        const double rr = bounding_[i] + bounding_[j];
        const Vec2 d(q(3 * j) - q(3 * i), q(3 * j + 1) - q(3 * i + 1));
        if (d.squaredNorm() < rr * rr)
          evaluate_pair(q, i, j, Vec2::Zero(), I, jacobian, out, sum_force);
      }
    }
  }
  out.mean_contact_force = out.contacts.empty() ? 0.0 : sum_force / out.contacts.size();
}

void StaticContacts::evaluate_pair(const Eigen::VectorXd& q, int i, int j, const Vec2& image,
                                   const Eigen::Matrix2d& F, bool jacobian, StaticContactState& out,
                                   double& sum_force) const {
  const Vec2 shift = F * image;
  const Vec2 xi(q(3 * i), q(3 * i + 1)), xj = Vec2(q(3 * j), q(3 * j + 1)) + shift;
  const PolygonView pi{world_.data() + offset_[i], offset_[i + 1] - offset_[i]};
  PolygonView pj{world_.data() + offset_[j], offset_[j + 1] - offset_[j]};
  if (shift.x() != 0 || shift.y() != 0) {
    image_world_.resize(pj.n);
    for (int k = 0; k < pj.n; ++k)
      image_world_[k] = pj.v[k] + shift;
    pj.v = image_world_.data();
  }
  // The plain kernel gives the values (the same with or without the Jacobian) and settles
  // the many pairs whose bounding circles overlap but whose polygons do not. Its shapes
  // are Sample's: rotated body normals, the bounding circle about the centre.
  const ConvexShape si{pi.v, world_normal_.data() + offset_[i], pi.n, xi, bounding_[i]};
  const ConvexShape sj{pj.v, world_normal_.data() + offset_[j], pj.n, xj, bounding_[j]};
  Overlap ov;
  OverlapDerivatives dov;
  if (!convex_overlap(si, sj, xj - xi, ov) ||
      (jacobian && !convex_overlap_derivatives(pi, xi, pj, xj, dov)))
    return;
  StaticContact ct;
  ct.i = i;
  ct.j = j;
  ct.point = ov.centroid;
  ct.normal = ov.normal;
  ct.area = ov.area;
  ct.image = image;
  const double k = law_.stiffness / law_.characteristic_length(radius_[i], radius_[j]);
  ct.force = k * ct.area * ct.normal;
  const Vec2 li = ct.point - xi, lj = ct.point - xj;
  const double mj = cross(lj, ct.force), mi = -cross(li, ct.force);
  out.resultant.segment<2>(3 * i) -= ct.force;
  out.resultant(3 * i + 2) += mi;
  out.resultant.segment<2>(3 * j) += ct.force;
  out.resultant(3 * j + 2) += mj;
  if (periodic_) {
    const int f0 = 3 * grains();
    for (int a = 0; a < 2; ++a)
      for (int b = 0; b < 2; ++b)
        out.resultant(f0 + 2 * a + b) += ct.force(a) * image(b);
  }
  ++out.contact_count[i];
  ++out.contact_count[j];
  sum_force += ct.force.norm();
  out.max_overlap_ratio = std::max(out.max_overlap_ratio, ct.area / std::min(area_[i], area_[j]));
  if (jacobian) {
    const Eigen::Matrix<double, 2, 6> df = k * (ct.normal * dov.area + ct.area * dov.normal);
    Eigen::Matrix<double, 2, 6> dli = dov.centroid, dlj = dov.centroid;
    dli(0, 0) -= 1.0;
    dli(1, 1) -= 1.0;
    dlj(0, 3) -= 1.0;
    dlj(1, 4) -= 1.0;
    ct.block.row(0) = -df.row(0);
    ct.block.row(1) = -df.row(1);
    ct.block.row(2) = -d_cross(li, dli, ct.force, df);
    ct.block.row(3) = df.row(0);
    ct.block.row(4) = df.row(1);
    ct.block.row(5) = d_cross(lj, dlj, ct.force, df);
  }
  out.contacts.push_back(ct);
}

} // namespace cosmic::micro
