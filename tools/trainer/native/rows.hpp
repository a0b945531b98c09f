// Row-major activation matrices of the native trainer and the row operations of the wiring
// (gather, scatter, pooled means). Private to the native backend.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace pushgn::train::native {

// A row-major matrix whose storage only grows: reshaping to a size seen before allocates nothing.
template <class T>
struct Rows {
  std::vector<T> data;
  std::size_t rows = 0, cols = 0;

  void shape(std::size_t r, std::size_t c) {
    rows = r;
    cols = c;
    if (data.size() < r * c) data.resize(r * c);
  }
  void zero(std::size_t r, std::size_t c) {
    shape(r, c);
    std::fill_n(data.begin(), r * c, T(0));
  }
  T* ptr() { return data.data(); }
  const T* ptr() const { return data.data(); }
  T* row(std::size_t i) { return data.data() + i * cols; }
  const T* row(std::size_t i) const { return data.data() + i * cols; }
};

// y = x (the used rows only; copying the vectors would copy their whole capacity).
template <class T>
void assign(Rows<T>& y, const Rows<T>& x) {
  y.shape(x.rows, x.cols);
  std::copy_n(x.data.begin(), x.rows * x.cols, y.data.begin());
}

// y = a + b.
template <class T>
void assign_sum(Rows<T>& y, const Rows<T>& a, const Rows<T>& b) {
  y.shape(a.rows, a.cols);
  const std::size_t n = a.rows * a.cols;
  for (std::size_t i = 0; i < n; ++i) y.data[i] = a.data[i] + b.data[i];
}

// y[r] += x[index[r]] for every row r of y.
template <class T>
void add_gathered(Rows<T>& y, const Rows<T>& x, const std::int32_t* index) {
  for (std::size_t r = 0; r < y.rows; ++r) {
    T* out = y.row(r);
    const T* in = x.row(static_cast<std::size_t>(index[r]));
    for (std::size_t c = 0; c < y.cols; ++c) out[c] += in[c];
  }
}

// y[index[r]] += x[r] for every row r of x, in ascending r (a fixed summation order).
template <class T>
void scatter_add(Rows<T>& y, const Rows<T>& x, const std::int32_t* index) {
  for (std::size_t r = 0; r < x.rows; ++r) {
    T* out = y.row(static_cast<std::size_t>(index[r]));
    const T* in = x.row(r);
    for (std::size_t c = 0; c < x.cols; ++c) out[c] += in[c];
  }
}

// Mean aggregation: y[r] /= count[r] where count[r] > 0 (a zero count pooled nothing). The same
// division as the runtime's, so a trained model sees the pooled values it will be run with.
template <class T>
void divide_rows(Rows<T>& y, const std::vector<T>& count) {
  for (std::size_t r = 0; r < y.rows; ++r) {
    if (count[r] <= T(0)) continue;
    T* out = y.row(r);
    for (std::size_t c = 0; c < y.cols; ++c) out[c] /= count[r];
  }
}

}  // namespace pushgn::train::native
