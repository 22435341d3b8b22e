#include "grid_labels.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <sstream>

namespace handeye::detection::internal {
namespace {

// Lines of equally spaced target points, each as ids in order along the line.
std::vector<std::vector<int>> EquallySpacedLines(const TargetSpec& t) {
  std::vector<std::vector<int>> lines;
  for (int r = 0; r < t.rows; ++r) {
    std::vector<int> row;
    for (int c = 0; c < t.cols; ++c) row.push_back(r * t.cols + c);
    lines.push_back(row);
  }
  if (t.type == TargetType::kCirclesAsymmetric) {
    // Column c of rows of one parity: the same x, rows 2 apart.
    for (int parity = 0; parity < 2; ++parity) {
      for (int c = 0; c < t.cols; ++c) {
        std::vector<int> col;
        for (int r = parity; r < t.rows; r += 2) col.push_back(r * t.cols + c);
        lines.push_back(col);
      }
    }
  } else {
    for (int c = 0; c < t.cols; ++c) {
      std::vector<int> col;
      for (int r = 0; r < t.rows; ++r) col.push_back(r * t.cols + c);
      lines.push_back(col);
    }
  }
  return lines;
}

// Least-squares homography (DLT with Hartley normalisation) from target xy to pixels; false when
// degenerate.
bool FitHomography(const std::vector<Eigen::Vector2d>& from, const std::vector<Eigen::Vector2d>& to,
                   Eigen::Matrix3d* h) {
  const std::size_t n = from.size();
  if (n < 4) return false;
  auto normaliser = [](const std::vector<Eigen::Vector2d>& p) {
    Eigen::Vector2d mean = Eigen::Vector2d::Zero();
    for (const auto& q : p) mean += q;
    mean /= static_cast<double>(p.size());
    double d = 0;
    for (const auto& q : p) d += (q - mean).norm();
    d /= static_cast<double>(p.size());
    const double s = d > 0 ? std::sqrt(2.0) / d : 1.0;
    Eigen::Matrix3d t;
    t << s, 0, -s * mean.x(), 0, s, -s * mean.y(), 0, 0, 1;
    return t;
  };
  const Eigen::Matrix3d ta = normaliser(from), tb = normaliser(to);
  Eigen::MatrixXd a(2 * n, 9);
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d p = ta * from[i].homogeneous();
    const Eigen::Vector3d q = tb * to[i].homogeneous();
    a.row(static_cast<Eigen::Index>(2 * i)) << -p.x(), -p.y(), -1, 0, 0, 0, q.x() * p.x(), q.x() * p.y(), q.x();
    a.row(static_cast<Eigen::Index>(2 * i + 1)) << 0, 0, 0, -p.x(), -p.y(), -1, q.y() * p.x(), q.y() * p.y(), q.y();
  }
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(a, Eigen::ComputeFullV);
  const Eigen::VectorXd v = svd.matrixV().col(8);
  Eigen::Matrix3d hn;
  hn << v(0), v(1), v(2), v(3), v(4), v(5), v(6), v(7), v(8);
  *h = tb.inverse() * hn * ta;
  return h->allFinite() && std::abs((*h)(2, 2)) > 0;
}

Eigen::Vector2d Apply(const Eigen::Matrix3d& h, const Eigen::Vector2d& p) {
  return (h * p.homogeneous()).hnormalized();
}

// The orders a grid detector may report the points in, each as a permutation: perm[n] is the
// target id of the detector's n-th point. The detector numbers its points row by row in a layout
// of its own: for asymmetric grids either the target's (first row not offset) or the one whose
// first row is offset; either layout may come turned or mirrored. So for every layout V and every
// symmetry T of the points' bounding box (identity, two mirrors, half turn) that maps the target's
// points onto V's, the detector's point n is the target point T^-1(V(n)).
std::vector<std::vector<int>> CandidateOrders(const TargetSpec& t) {
  const std::vector<Eigen::Vector3d> pts = t.PointsInTarget();
  std::vector<std::vector<Eigen::Vector2d>> layouts(1);
  for (const Eigen::Vector3d& p : pts) layouts[0].push_back(p.head<2>());
  if (t.type == TargetType::kCirclesAsymmetric) {
    layouts.emplace_back();
    for (int id = 0; id < t.PointCount(); ++id) {
      const int r = id / t.cols, c = id % t.cols;
      layouts[1].emplace_back((2 * c + 1 - r % 2) * t.pitch_m, r * t.pitch_m);
    }
  }
  const Eigen::Vector3d c = t.Centre();
  const double tol = 1e-6 * t.pitch_m;
  auto find = [&](const Eigen::Vector2d& q) {
    for (std::size_t m = 0; m < pts.size(); ++m)
      if ((pts[m].head<2>() - q).norm() < tol) return static_cast<int>(m);
    return -1;
  };
  std::vector<std::vector<int>> out;
  const double signs[4][2] = {{1, 1}, {-1, 1}, {1, -1}, {-1, -1}};
  for (const auto& layout : layouts) {
    for (const auto& s : signs) {
      // T is its own inverse: T^-1(V(n)) = T(V(n)).
      std::vector<int> perm(layout.size(), -1);
      bool ok = true;
      for (std::size_t n = 0; n < layout.size() && ok; ++n) {
        const Eigen::Vector2d q(c.x() + s[0] * (layout[n].x() - c.x()), c.y() + s[1] * (layout[n].y() - c.y()));
        perm[n] = find(q);
        ok = perm[n] >= 0;
      }
      if (ok) out.push_back(perm);
    }
  }
  return out;
}

}  // namespace

bool LabelFullGrid(const TargetSpec& target, std::vector<Eigen::Vector2d>* points_px, std::string* why) {
  const std::vector<Eigen::Vector3d> model = target.PointsInTarget();
  const std::size_t n = model.size();
  if (points_px->size() != n) {
    if (why) *why = "got " + std::to_string(points_px->size()) + " points for " + std::to_string(n);
    return false;
  }
  std::vector<Eigen::Vector2d> model_xy;
  for (const Eigen::Vector3d& p : model) model_xy.push_back(p.head<2>());
  // Distance of every detected point to its nearest detected neighbour (order-free): the local
  // point spacing, against which a labelling's residuals are judged.
  std::vector<double> nearest(n, std::numeric_limits<double>::infinity());
  for (std::size_t a = 0; a < n; ++a)
    for (std::size_t b = 0; b < n; ++b)
      if (a != b) nearest[a] = std::min(nearest[a], ((*points_px)[a] - (*points_px)[b]).norm());
  const Eigen::Vector2d centre = target.Centre().head<2>();
  const double d = 1e-3 * target.pitch_m;
  auto clockwise = [&](const Eigen::Matrix3d& h) {
    const Eigen::Vector2d o = Apply(h, centre), x = Apply(h, centre + Eigen::Vector2d(d, 0)) - o,
                          y = Apply(h, centre + Eigen::Vector2d(0, d)) - o;
    return x.x() * y.y() - x.y() * y.x() > 0;
  };
  // Every target point's nearest detected point under `h`: a labelling when one-to-one and
  // within a quarter of the local spacing; then refitted on all points.
  auto relabel = [&](const Eigen::Matrix3d& h, std::vector<Eigen::Vector2d>* labelled, double* worst) {
    std::vector<bool> used(n, false);
    labelled->assign(n, Eigen::Vector2d::Zero());
    *worst = 0;
    for (std::size_t m = 0; m < n; ++m) {
      const Eigen::Vector2d q = Apply(h, model_xy[m]);
      std::size_t best = 0;
      for (std::size_t k = 1; k < n; ++k)
        if (((*points_px)[k] - q).squaredNorm() < ((*points_px)[best] - q).squaredNorm()) best = k;
      const double e = ((*points_px)[best] - q).norm();
      *worst = std::max(*worst, e / nearest[best]);
      if (used[best] || !(e < 0.25 * nearest[best])) return false;
      used[best] = true;
      (*labelled)[m] = (*points_px)[best];
    }
    Eigen::Matrix3d refit;
    if (!FitHomography(model_xy, *labelled, &refit)) return false;
    for (std::size_t m = 0; m < n; ++m)
      *worst = std::max(*worst, (Apply(refit, model_xy[m]) - (*labelled)[m]).norm() / nearest[m]);
    return *worst < 0.25 && clockwise(refit);
  };
  double best_residual = std::numeric_limits<double>::infinity();
  std::vector<Eigen::Vector2d> labelled;
  for (const std::vector<int>& perm : CandidateOrders(target)) {
    std::vector<Eigen::Vector2d> ordered(n);
    for (std::size_t k = 0; k < n; ++k) ordered[static_cast<std::size_t>(perm[k])] = (*points_px)[k];
    Eigen::Matrix3d h;
    double worst = 0;
    if (FitHomography(model_xy, ordered, &h) && relabel(h, &labelled, &worst)) {
      *points_px = labelled;
      return true;
    }
    best_residual = std::min(best_residual, worst);
  }
  // The detector's order may be right only row by row: OpenCV 4.6 returns the rows of an
  // asymmetric grid with an even number of rows in the wrong order (pairs of rows swapped). Its
  // rows (consecutive groups of `cols` points) are then sorted across the grid (the image of the
  // target's parallel rows keeps their order along any transversal) and each row along the first
  // row's direction, and the candidate orders are tried on that scan.
  const int cols = target.cols, rows = target.rows;
  std::vector<Eigen::Vector2d> centroid(static_cast<std::size_t>(rows), Eigen::Vector2d::Zero());
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) centroid[static_cast<std::size_t>(r)] += (*points_px)[static_cast<std::size_t>(r * cols + c)] / cols;
  const Eigen::Vector2d along0 =
      ((*points_px)[static_cast<std::size_t>(cols - 1)] - (*points_px)[0]).normalized();
  const Eigen::Vector2d across(-along0.y(), along0.x());
  std::vector<int> row_order(static_cast<std::size_t>(rows));
  for (int r = 0; r < rows; ++r) row_order[static_cast<std::size_t>(r)] = r;
  std::stable_sort(row_order.begin(), row_order.end(), [&](int a, int b) {
    return centroid[static_cast<std::size_t>(a)].dot(across) < centroid[static_cast<std::size_t>(b)].dot(across);
  });
  std::vector<Eigen::Vector2d> scan;
  for (int r : row_order) {
    std::vector<Eigen::Vector2d> row((*points_px).begin() + r * cols, (*points_px).begin() + (r + 1) * cols);
    std::stable_sort(row.begin(), row.end(), [&](const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return a.dot(along0) < b.dot(along0); });
    scan.insert(scan.end(), row.begin(), row.end());
  }
  for (const std::vector<int>& perm : CandidateOrders(target)) {
    std::vector<Eigen::Vector2d> ordered(n);
    for (std::size_t k = 0; k < n; ++k) ordered[static_cast<std::size_t>(perm[k])] = scan[k];
    Eigen::Matrix3d h;
    double worst = 0;
    if (FitHomography(model_xy, ordered, &h) && relabel(h, &labelled, &worst)) {
      *points_px = labelled;
      return true;
    }
    best_residual = std::min(best_residual, worst);
  }
  if (why) {
    std::ostringstream os;
    os << "the detected points are not a view of the " << target.ToText()
       << " grid (no labelling fits a homography: best residual " << best_residual << " of the point spacing)";
    *why = os.str();
  }
  return false;
}

double GridIrregularity(const TargetSpec& target, const std::vector<Eigen::Vector2d>& p) {
  double worst = 0;
  for (const std::vector<int>& line : EquallySpacedLines(target)) {
    const int n = static_cast<int>(line.size());
    if (n < 4) continue;
    const int k = std::max(1, (n - 1) / 3);
    for (int i = 0; i + 3 * k < n; ++i) {
      const Eigen::Vector2d a = p[static_cast<std::size_t>(line[static_cast<std::size_t>(i)])];
      const Eigen::Vector2d b = p[static_cast<std::size_t>(line[static_cast<std::size_t>(i + k)])];
      const Eigen::Vector2d c = p[static_cast<std::size_t>(line[static_cast<std::size_t>(i + 2 * k)])];
      const Eigen::Vector2d d = p[static_cast<std::size_t>(line[static_cast<std::size_t>(i + 3 * k)])];
      const double ad = (d - a).norm();
      if (!(ad > 0)) return std::numeric_limits<double>::infinity();
      const Eigen::Vector2d dir = (d - a) / ad, normal(-dir.y(), dir.x());
      const double sb = (b - a).dot(dir), sc = (c - a).dot(dir);
      worst = std::max(worst, std::max(std::abs((b - a).dot(normal)), std::abs((c - a).dot(normal))) / (ad / 3.0));
      const double bc = sc - sb;
      if (!(bc > 0) || !(sb > 0) || !(sc < ad)) return std::numeric_limits<double>::infinity();
      worst = std::max(worst, std::abs((sc * (ad - sb)) / (bc * ad) / (4.0 / 3.0) - 1.0));
    }
  }
  return worst;
}

std::vector<double> NeighbourSpacingPx(const TargetSpec& target, const std::vector<Eigen::Vector2d>& p) {
  std::vector<double> best(p.size(), std::numeric_limits<double>::infinity());
  auto pair = [&](std::size_t a, std::size_t b) {
    const double d = (p[a] - p[b]).norm();
    best[a] = std::min(best[a], d);
    best[b] = std::min(best[b], d);
  };
  for (const std::vector<int>& line : EquallySpacedLines(target))
    for (std::size_t i = 0; i + 1 < line.size(); ++i) pair(static_cast<std::size_t>(line[i]), static_cast<std::size_t>(line[i + 1]));
  if (target.type == TargetType::kCirclesAsymmetric) {
    // Diagonal neighbours (s sqrt(2) apart) are nearer than the lines' (2 s).
    for (int r = 0; r + 1 < target.rows; ++r) {
      for (int c = 0; c < target.cols; ++c) {
        const int k = r * target.cols + c;
        const int shift = r % 2 == 0 ? -1 : 0;  // row r + 1 is offset by +s (even r) or -s (odd r)
        for (int dc : {shift, shift + 1}) {
          if (c + dc < 0 || c + dc >= target.cols) continue;
          pair(static_cast<std::size_t>(k), static_cast<std::size_t>(k + target.cols + dc));
        }
      }
    }
  }
  return best;
}

}  // namespace handeye::detection::internal
