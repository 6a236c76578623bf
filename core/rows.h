// Rows: a sequence of equally long vectors (one image or one set of depths per sample) stored as flat rows in one
// block of doubles. A std::vector<ImageVec> takes 520 bytes per image and a std::vector<PointVec> 264 bytes per
// set of depths whatever the number of points (room for kMaxPoints); for 4 points that is 7 and 8 times the
// memory, and as many pages to fault in, as the numbers themselves.
#pragma once

#include <algorithm>
#include <cstddef>
#include <iterator>
#include <limits>
#include <memory>
#include <utility>

#include <Eigen/Core>

namespace vsplan {

// Read like a vector of vectors: rows[k], front(), back() and the elements of a range-for are Eigen maps of one
// row (they convert to ImageVec / PointVec where a function takes one). A row stays valid until the next call
// that adds rows. The storage is a plain array, not a std::vector<double>: adding a row writes it once (a
// vector's resize() zero-fills first, its insert() calls memmove for 8 doubles), and a reserved block is written
// only where rows go.
class Rows {
 public:
  using Row = Eigen::Map<const Eigen::VectorXd>;
  using MutableRow = Eigen::Map<Eigen::VectorXd>;
  class Iterator {
   public:
    using iterator_category = std::input_iterator_tag;
    using value_type = Eigen::VectorXd;
    using difference_type = std::ptrdiff_t;
    using pointer = void;
    using reference = Row;
    Iterator(const Rows* rows, size_t k) : rows_(rows), k_(k) {}
    Row operator*() const { return (*rows_)[k_]; }
    Iterator& operator++() {
      ++k_;
      return *this;
    }
    bool operator==(const Iterator& o) const { return k_ == o.k_; }
    bool operator!=(const Iterator& o) const { return k_ != o.k_; }

   private:
    const Rows* rows_;
    size_t k_;
  };

  Rows() = default;
  Rows(const Rows& o) : rows_(o.rows_), dim_(o.dim_) {
    if (o.used() > 0) {
      Reallocate(o.used(), false);
      std::copy(o.data_.get(), o.data_.get() + o.used(), data_.get());
    }
  }
  Rows(Rows&& o) noexcept : data_(std::move(o.data_)), capacity_(o.capacity_), rows_(o.rows_), dim_(o.dim_) {
    o.capacity_ = o.rows_ = 0;
    o.dim_ = 0;
  }
  Rows& operator=(const Rows& o) {
    if (this != &o) {
      if (o.used() > capacity_) Reallocate(o.used(), false);
      std::copy(o.data_.get(), o.data_.get() + o.used(), data_.get());
      rows_ = o.rows_;
      dim_ = o.dim_;
    }
    return *this;
  }
  Rows& operator=(Rows&& o) noexcept {
    if (this != &o) {
      data_ = std::move(o.data_);
      capacity_ = o.capacity_;
      rows_ = o.rows_;
      dim_ = o.dim_;
      o.capacity_ = o.rows_ = 0;
      o.dim_ = 0;
    }
    return *this;
  }

  size_t size() const { return rows_; }
  bool empty() const { return rows_ == 0; }
  int dim() const { return dim_; }  // doubles per row (0 before the first row)
  Row operator[](size_t k) const { return Row(data_.get() + k * static_cast<size_t>(dim_), dim_); }
  Row front() const { return (*this)[0]; }
  Row back() const { return (*this)[rows_ - 1]; }
  MutableRow mutable_row(size_t k) { return MutableRow(data_.get() + k * static_cast<size_t>(dim_), dim_); }
  MutableRow mutable_back() { return mutable_row(rows_ - 1); }
  Iterator begin() const { return Iterator(this, 0); }
  Iterator end() const { return Iterator(this, rows_); }
  const double* data() const { return data_.get(); }

  // Every row has the size of the first (the same points all along a path or a run): a shorter vector is padded
  // with NaN, and a longer one is stored as a row of NaN (cutting it would drop numbers without a trace; a NaN is
  // what a plan's shape check, MalformedPlan in core/planner.h, refuses). A plain vector or a map is copied from
  // where it is; an expression is evaluated first, into a plain vector of its own bounded size (no heap for
  // ImageVec and PointVec expressions).
  template <typename Derived>
  void push_back(const Eigen::DenseBase<Derived>& v) {
    if constexpr ((int(Derived::Flags) & Eigen::DirectAccessBit) != 0 && int(Derived::InnerStrideAtCompileTime) == 1) {
      push_back(v.derived().data(), static_cast<int>(v.size()));
    } else {
      const Eigen::Matrix<double, Eigen::Dynamic, 1, 0, Derived::MaxSizeAtCompileTime, 1> e = v;
      push_back(e.data(), static_cast<int>(e.size()));
    }
  }
  void push_back(const double* v, int size) {
    const size_t at = used();
    if (size == dim_ && at + static_cast<size_t>(size) <= capacity_) {  // the common case: a reserved row
      CopyRow(v, size, data_.get() + at);
      ++rows_;
      return;
    }
    PushBackGrowing(v, size);
  }
  // Appends rows [first, other.size()) of `other` (which has this one's dim(), or this one is empty).
  void append(const Rows& other, size_t first = 0) {
    if (first >= other.rows_) return;
    if (rows_ == 0) dim_ = other.dim_;
    const size_t d = static_cast<size_t>(dim_), add = (other.rows_ - first) * d;
    if (used() + add > capacity_) Reallocate(std::max(used() + add, 2 * capacity_));
    std::copy(other.data_.get() + first * d, other.data_.get() + other.rows_ * d, data_.get() + used());
    rows_ += other.rows_ - first;
  }
  // Room for `rows` rows of `dim` doubles (dim is taken as the row size if no row is there yet).
  void reserve(size_t rows, int dim) {
    if (rows_ == 0) dim_ = dim;
    const size_t want = rows * static_cast<size_t>(dim_);
    if (want > capacity_) Reallocate(want);
  }
  size_t capacity() const { return dim_ > 0 ? capacity_ / static_cast<size_t>(dim_) : 0; }
  // To `rows` rows: the first ones kept, new ones (of dim() doubles) NaN.
  void resize(size_t rows) {
    const size_t want = rows * static_cast<size_t>(dim_);
    if (want > capacity_) Reallocate(want);
    for (size_t i = used(); i < want; ++i) data_[i] = std::numeric_limits<double>::quiet_NaN();
    rows_ = rows;
  }
  void pop_back() { resize(rows_ - 1); }
  void clear() {  // keeps the storage
    rows_ = 0;
    dim_ = 0;
  }

 private:
  size_t used() const { return rows_ * static_cast<size_t>(dim_); }
  static void CopyRow(const double* __restrict from, int n, double* __restrict to) {
    for (int i = 0; i < n; ++i) to[i] = from[i];
  }
  // Out of line: the common case above stays small enough to inline into a planner's loop.
  __attribute__((noinline)) void PushBackGrowing(const double* v, int size) {
    if (rows_ == 0) dim_ = size;
    const int n = std::min(dim_, size);
    const size_t at = used();
    if (at + static_cast<size_t>(dim_) > capacity_) Reallocate(std::max(at + static_cast<size_t>(dim_), 2 * capacity_));
    double* row = data_.get() + at;
    const int kept = size > dim_ ? 0 : n;  // a longer row: all NaN
    CopyRow(v, kept, row);
    for (int i = kept; i < dim_; ++i) row[i] = std::numeric_limits<double>::quiet_NaN();
    ++rows_;
  }
  // Storage for `capacity` doubles, not initialised (a row is written when it is added); the rows there are
  // copied over if `keep`.
  void Reallocate(size_t capacity, bool keep = true) {
    std::unique_ptr<double[]> fresh(new double[capacity]);
    if (keep && data_) std::copy(data_.get(), data_.get() + used(), fresh.get());
    data_ = std::move(fresh);
    capacity_ = capacity;
  }

  std::unique_ptr<double[]> data_;
  size_t capacity_ = 0;  // doubles
  size_t rows_ = 0;
  int dim_ = 0;
};

}  // namespace vsplan
