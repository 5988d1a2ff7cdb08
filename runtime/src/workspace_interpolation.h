#pragma once
// The one-dimensional pieces of the workspace schedule's tensor-product interpolation
// (workspace_schedule.h, WorkspaceInterpolation): the cell search and the cubic Hermite weights.
// Allocation-free; shared by the table builder (the stencil of a cell) and the evaluation.
#include <algorithm>
#include <vector>

namespace cdpm::detail {

// The nodes the cubic weights of cell i use on an axis of `size` nodes: [start, start + count).
inline void CubicWindow(int size, int i, int* start, int* count) {
  *count = std::min(size, 4);
  *start = size >= 4 ? std::clamp(i - 1, 0, size - 4) : 0;
}

// Adds scale × (the weights of the slope at node k) to w (indexed from `start`): the derivative
// at x_k of the quadratic through the node and its two neighbours (one-sided at the ends), so the
// Hermite interpolant is exact on quadratics; the secant on a 2-node axis.
inline void AddSlopeWeights(const std::vector<double>& x, int k, double scale, int start, double* w) {
  const int size = static_cast<int>(x.size());
  if (size == 2) {
    const double h = x[1] - x[0];
    w[0 - start] -= scale / h;
    w[1 - start] += scale / h;
    return;
  }
  const int q = std::clamp(k - 1, 0, size - 3);
  const double x0 = x[q], x1 = x[q + 1], x2 = x[q + 2], xk = x[k];
  w[q - start] += scale * ((xk - x1) + (xk - x2)) / ((x0 - x1) * (x0 - x2));
  w[q + 1 - start] += scale * ((xk - x0) + (xk - x2)) / ((x1 - x0) * (x1 - x2));
  w[q + 2 - start] += scale * ((xk - x0) + (xk - x1)) / ((x2 - x0) * (x2 - x1));
}

// The weights of the cubic Hermite interpolant on cell i at local coordinate t in [0, 1], over
// the nodes [start, start + count) of CubicWindow. At t = 0 the weight of node i is exactly 1 and
// every other exactly 0 (the nodes are reproduced bit for bit).
inline void CubicWeights(const std::vector<double>& x, int i, double t, int* start, int* count,
                         double w[4]) {
  CubicWindow(static_cast<int>(x.size()), i, start, count);
  w[0] = w[1] = w[2] = w[3] = 0.0;
  const double h = x[i + 1] - x[i];
  const double t2 = t * t, t3 = t2 * t;
  w[i - *start] += 2 * t3 - 3 * t2 + 1;
  w[i + 1 - *start] += -2 * t3 + 3 * t2;
  AddSlopeWeights(x, i, h * (t3 - 2 * t2 + t), *start, w);
  AddSlopeWeights(x, i + 1, h * (t3 - t2), *start, w);
}

// The cell i (0 <= i <= size − 2) with x[i] <= v <= x[i + 1], for v already clamped into the axis.
inline int FindCell(const std::vector<double>& x, double v) {
  const int size = static_cast<int>(x.size());
  const int i = static_cast<int>(std::upper_bound(x.begin(), x.end(), v) - x.begin()) - 1;
  return std::clamp(i, 0, size - 2);
}

}  // namespace cdpm::detail
