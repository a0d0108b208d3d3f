#include "stages/tsne/tsne_gradient.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include <glog/logging.h>

#include "pipeline/core/parallel.h"

namespace comand::tsne::internal {
namespace {

constexpr int kMaxDepth = 64;  // quadtree levels; coincident points stop it

// One quadtree cell. Children are 4 consecutive nodes starting at
// first_child (-1: a leaf); a leaf's points are order_[begin, end).
struct Node {
  double cx = 0, cy = 0, half = 0;  // square cell: centre and half width
  double com_x = 0, com_y = 0;      // centre of mass of its points
  int count = 0;
  int first_child = -1;
  int begin = 0, end = 0;
};

// Built serially each iteration, so its layout (and every sum derived from
// it) depends on y alone.
class QuadTree {
 public:
  explicit QuadTree(const RowMatrixXd& y) : y_(y) {
    const int n = static_cast<int>(y.rows());
    order_.resize(n);
    for (int i = 0; i < n; ++i) order_[i] = i;
    scratch_.resize(n);
    const double min_x = y.col(0).minCoeff(), max_x = y.col(0).maxCoeff();
    const double min_y = y.col(1).minCoeff(), max_y = y.col(1).maxCoeff();
    Node root;
    root.cx = 0.5 * (min_x + max_x);
    root.cy = 0.5 * (min_y + max_y);
    // Slightly larger than the extent so the max lands inside.
    root.half =
        0.5 * std::max(max_x - min_x, max_y - min_y) * (1 + 1e-6) + 1e-12;
    root.begin = 0;
    root.end = n;
    nodes_.reserve(2 * n + 4);
    nodes_.push_back(root);
    min_half_ = root.half * 1e-9;
    Split(0, 0);
  }

  // Repulsive terms for point i: *sum_q += sum_j q_ij (unnormalised), and
  // (*neg_x, *neg_y) += sum_j q_ij^2 (y_i - y_j), over all j != i.
  void Repulsion(
      int i, double theta, double* sum_q, double* neg_x, double* neg_y) const {
    const double xi = y_(i, 0), yi = y_(i, 1);
    const double theta2 = theta * theta;
    // Depth <= kMaxDepth and 3 siblings wait per level: this never overflows.
    int stack[4 * kMaxDepth + 8];
    int top = 0;
    stack[top++] = 0;
    while (top > 0) {
      const Node& node = nodes_[stack[--top]];
      if (node.count == 0) continue;
      if (node.first_child < 0) {
        // Leaves are summed point by point, which skips i itself exactly.
        for (int k = node.begin; k < node.end; ++k) {
          const int j = order_[k];
          if (j == i) continue;
          AddTerm(xi - y_(j, 0), yi - y_(j, 1), 1.0, sum_q, neg_x, neg_y);
        }
        continue;
      }
      const double dx = xi - node.com_x, dy = yi - node.com_y;
      const double d2 = dx * dx + dy * dy;
      const double width = 2 * node.half;
      if (width * width < theta2 * d2) {
        AddTerm(dx, dy, node.count, sum_q, neg_x, neg_y);
      } else {
        for (int c = 3; c >= 0; --c) stack[top++] = node.first_child + c;
      }
    }
  }

 private:
  static void AddTerm(double dx,
                      double dy,
                      double weight,
                      double* sum_q,
                      double* neg_x,
                      double* neg_y) {
    const double q = 1.0 / (1.0 + dx * dx + dy * dy);
    *sum_q += weight * q;
    const double m = weight * q * q;
    *neg_x += m * dx;
    *neg_y += m * dy;
  }

  void Split(int index, int depth) {
    Node node = nodes_[index];
    node.count = node.end - node.begin;
    double sx = 0, sy = 0;
    for (int k = node.begin; k < node.end; ++k) {
      sx += y_(order_[k], 0);
      sy += y_(order_[k], 1);
    }
    if (node.count > 0) {
      node.com_x = sx / node.count;
      node.com_y = sy / node.count;
    }
    // Coincident points would split forever: stop at a tiny width.
    if (node.count <= 1 || depth >= kMaxDepth || node.half < min_half_) {
      nodes_[index] = node;
      return;
    }
    // Stable partition of the range into quadrants (q = east + 2 * north).
    int counts[4] = {0, 0, 0, 0};
    auto quadrant = [&](int j) {
      return (y_(j, 0) >= node.cx ? 1 : 0) + (y_(j, 1) >= node.cy ? 2 : 0);
    };
    for (int k = node.begin; k < node.end; ++k) ++counts[quadrant(order_[k])];
    int starts[4];
    starts[0] = node.begin;
    for (int q = 1; q < 4; ++q) starts[q] = starts[q - 1] + counts[q - 1];
    int fill[4] = {starts[0], starts[1], starts[2], starts[3]};
    for (int k = node.begin; k < node.end; ++k) {
      scratch_[fill[quadrant(order_[k])]++] = order_[k];
    }
    std::copy(scratch_.begin() + node.begin,
              scratch_.begin() + node.end,
              order_.begin() + node.begin);
    node.first_child = static_cast<int>(nodes_.size());
    nodes_[index] = node;
    const double h = node.half / 2;
    for (int q = 0; q < 4; ++q) {
      Node child;
      child.cx = node.cx + ((q & 1) ? h : -h);
      child.cy = node.cy + ((q & 2) ? h : -h);
      child.half = h;
      child.begin = starts[q];
      child.end = starts[q] + counts[q];
      nodes_.push_back(child);
    }
    for (int q = 0; q < 4; ++q) Split(node.first_child + q, depth + 1);
  }

  const RowMatrixXd& y_;
  std::vector<int> order_, scratch_;
  std::vector<Node> nodes_;
  double min_half_ = 0;
};

}  // namespace

void ExactGradient(const RowMatrixXf& p,
                   const RowMatrixXd& y,
                   double exaggeration,
                   int threads,
                   RowMatrixXd* grad) {
  const Eigen::Index n = y.rows();
  CHECK_EQ(p.rows(), n);
  CHECK_EQ(p.cols(), n);
  // Per-row partial sums; Z is summed serially in row order afterwards.
  std::vector<double> sum_q(n);
  RowMatrixXd pos(n, 2), neg(n, 2);
  // Dynamic: a busy machine deschedules one thread, and the other takes
  // over its rows. Each row is written by its own item, so any schedule
  // gives the same bits.
  ParallelFor(n, threads, Schedule::kDynamic, [&](int64_t i) {
    const double xi = y(i, 0), yi = y(i, 1);
    const float* p_row = p.row(i).data();
    const double* yd = y.data();
    double sq = 0, px = 0, py = 0, nx = 0, ny = 0;
    // j < i, then j > i: no branch in the loop body, so it vectorises.
    auto accumulate = [&](Eigen::Index begin, Eigen::Index end) {
      for (Eigen::Index j = begin; j < end; ++j) {
        const double dx = xi - yd[2 * j], dy = yi - yd[2 * j + 1];
        const double q = 1.0 / (1.0 + dx * dx + dy * dy);
        sq += q;
        const double a = p_row[j] * q;
        px += a * dx;
        py += a * dy;
        const double r = q * q;
        nx += r * dx;
        ny += r * dy;
      }
    };
    accumulate(0, i);
    accumulate(i + 1, n);
    sum_q[i] = sq;
    pos(i, 0) = px;
    pos(i, 1) = py;
    neg(i, 0) = nx;
    neg(i, 1) = ny;
  });
  double z = 0;
  for (double s : sum_q) z += s;
  z = std::max(z, 1e-300);
  *grad = 4.0 * (exaggeration * pos - neg / z);
}

void BarnesHutGradient(const SparseMatrixD& p,
                       const RowMatrixXd& y,
                       double exaggeration,
                       double theta,
                       int threads,
                       RowMatrixXd* grad) {
  const Eigen::Index n = y.rows();
  CHECK_EQ(p.rows(), n);
  const QuadTree tree(y);
  std::vector<double> sum_q(n);
  RowMatrixXd pos(n, 2), neg(n, 2);
  ParallelFor(n, threads, Schedule::kDynamic, [&](int64_t i) {
    const double xi = y(i, 0), yi = y(i, 1);
    double px = 0, py = 0;
    for (SparseMatrixD::InnerIterator it(p, i); it; ++it) {
      const double dx = xi - y(it.col(), 0), dy = yi - y(it.col(), 1);
      const double a = it.value() / (1.0 + dx * dx + dy * dy);
      px += a * dx;
      py += a * dy;
    }
    double sq = 0, nx = 0, ny = 0;
    tree.Repulsion(static_cast<int>(i), theta, &sq, &nx, &ny);
    sum_q[i] = sq;
    pos(i, 0) = px;
    pos(i, 1) = py;
    neg(i, 0) = nx;
    neg(i, 1) = ny;
  });
  double z = 0;
  for (double s : sum_q) z += s;
  z = std::max(z, 1e-300);
  *grad = 4.0 * (exaggeration * pos - neg / z);
}

}  // namespace comand::tsne::internal
