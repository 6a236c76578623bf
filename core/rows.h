// Rows: a sequence of equally long vectors (one image or one set of depths per sample) stored as flat rows in one
// std::vector<double>. A std::vector<ImageVec> takes 520 bytes per image and a std::vector<PointVec> 264 bytes
// per set of depths whatever the number of points (room for kMaxPoints); for 4 points that is 7 and 8 times the
// memory, and as many pages to fault in, as the numbers themselves.
#pragma once

#include <algorithm>
#include <cstddef>
#include <iterator>
#include <limits>
#include <vector>

#include <Eigen/Core>

namespace vsplan {

// Read like a vector of vectors: rows[k], front(), back() and the elements of a range-for are Eigen maps of one
// row (they convert to ImageVec / PointVec where a function takes one). A row stays valid until the next call
// that adds rows.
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

  size_t size() const { return rows_; }
  bool empty() const { return rows_ == 0; }
  int dim() const { return dim_; }  // doubles per row (0 before the first row)
  Row operator[](size_t k) const { return Row(data_.data() + k * static_cast<size_t>(dim_), dim_); }
  Row front() const { return (*this)[0]; }
  Row back() const { return (*this)[rows_ - 1]; }
  MutableRow mutable_row(size_t k) { return MutableRow(data_.data() + k * static_cast<size_t>(dim_), dim_); }
  MutableRow mutable_back() { return mutable_row(rows_ - 1); }
  Iterator begin() const { return Iterator(this, 0); }
  Iterator end() const { return Iterator(this, rows_); }
  const double* data() const { return data_.data(); }

  // Every row has the size of the first (the same points all along a path or a run): a shorter vector is padded
  // with NaN, a longer one cut.
  template <typename Derived>
  void push_back(const Eigen::DenseBase<Derived>& v) {
    if (rows_ == 0) dim_ = static_cast<int>(v.size());
    const int n = std::min(dim_, static_cast<int>(v.size()));
    const size_t at = data_.size();
    data_.resize(at + static_cast<size_t>(dim_), std::numeric_limits<double>::quiet_NaN());
    MutableRow(data_.data() + at, n) = v.head(n);
    ++rows_;
  }
  // Appends rows [first, other.size()) of `other` (which has this one's dim(), or this one is empty).
  void append(const Rows& other, size_t first = 0) {
    if (first >= other.rows_) return;
    if (rows_ == 0) dim_ = other.dim_;
    const size_t d = static_cast<size_t>(other.dim_);
    data_.insert(data_.end(), other.data_.begin() + static_cast<std::ptrdiff_t>(first * d), other.data_.end());
    rows_ += other.rows_ - first;
  }
  // Room for `rows` rows of `dim` doubles (dim is taken as the row size if no row is there yet).
  void reserve(size_t rows, int dim) {
    if (rows_ == 0) dim_ = dim;
    data_.reserve(rows * static_cast<size_t>(dim_));
  }
  size_t capacity() const { return dim_ > 0 ? data_.capacity() / static_cast<size_t>(dim_) : 0; }
  // To `rows` rows: the first ones kept, new ones (of dim() doubles) NaN.
  void resize(size_t rows) {
    data_.resize(rows * static_cast<size_t>(dim_), std::numeric_limits<double>::quiet_NaN());
    rows_ = rows;
  }
  void pop_back() { resize(rows_ - 1); }
  void clear() {  // keeps the storage
    data_.clear();
    rows_ = 0;
    dim_ = 0;
  }

 private:
  std::vector<double> data_;
  size_t rows_ = 0;
  int dim_ = 0;
};

}  // namespace vsplan
