#pragma once
// Values written to a byte string and read back bit for bit (a double travels as its
// 8 bytes), the form in which work items' results travel between ranks (ranks.hpp).
// Both sides are one archive call per value: `a(x, y, z)` writes with a ByteWriter and
// reads with a ByteReader, so a type's layout is written once, as
//   template <class A> void visit(A& a, T& t) { a(t.field, t.other); }
// in T's namespace (found by argument-dependent lookup).
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <cstring>
#include <optional>
#include <string>
#include <type_traits>
#include <vector>

#include "tactigrasp/core/error.hpp"

namespace tg {

class ByteWriter {
 public:
  template <class... T>
  ByteWriter& operator()(const T&... values) {
    (put(values), ...);
    return *this;
  }
  const std::string& bytes() const { return bytes_; }
  std::string take() { return std::move(bytes_); }

 private:
  template <class T>
  void put(const T& v) {
    if constexpr (std::is_arithmetic_v<T> || std::is_enum_v<T>) {
      bytes_.append(reinterpret_cast<const char*>(&v), sizeof v);
    } else if constexpr (std::is_same_v<T, std::string>) {
      put(static_cast<std::uint64_t>(v.size()));
      bytes_.append(v);
    } else if constexpr (std::is_base_of_v<Eigen::EigenBase<T>, T>) {  // a plain matrix or vector
      put(static_cast<std::int64_t>(v.rows()));
      put(static_cast<std::int64_t>(v.cols()));
      bytes_.append(reinterpret_cast<const char*>(v.data()), sizeof(typename T::Scalar) * v.size());
    } else if constexpr (requires { v.coeffs().data(); }) {  // Eigen::Quaternion
      put(v.coeffs());
    } else if constexpr (requires { v.matrix().data(); }) {  // Eigen::Transform (Pose)
      put(v.matrix());
    } else if constexpr (requires { v.has_value(); }) {  // std::optional: whether, then the value
      put(v.has_value());
      if (v) put(*v);
    } else if constexpr (requires { v.begin(); v.size(); }) {  // std::vector, std::array
      put(static_cast<std::uint64_t>(v.size()));
      for (const auto& e : v) put(e);
    } else {
      visit(*this, const_cast<T&>(v));  // writing never changes it
    }
  }
  std::string bytes_;
};

class ByteReader {
 public:
  explicit ByteReader(const std::string& bytes) : bytes_(bytes) {}
  template <class... T>
  ByteReader& operator()(T&... values) {
    (get(values), ...);
    return *this;
  }
  bool at_end() const { return pos_ == bytes_.size(); }

 private:
  void raw(void* to, std::size_t n) {
    if (n > bytes_.size() - pos_) throw Error("message from another rank: truncated");
    if (n == 0) return;  // an empty matrix's data() is null, which memcpy must not be given
    std::memcpy(to, bytes_.data() + pos_, n);
    pos_ += n;
  }
  std::size_t count() {
    std::uint64_t n = 0;
    get(n);
    if (n > bytes_.size() - pos_) throw Error("message from another rank: truncated");  // each element >= 1 byte
    return static_cast<std::size_t>(n);
  }
  template <class T>
  void get(T& v) {
    if constexpr (std::is_arithmetic_v<T> || std::is_enum_v<T>) {
      raw(&v, sizeof v);
    } else if constexpr (std::is_same_v<T, std::string>) {
      v.resize(count());
      raw(v.data(), v.size());
    } else if constexpr (std::is_base_of_v<Eigen::EigenBase<T>, T>) {
      std::int64_t rows = 0, cols = 0;
      get(rows), get(cols);
      if (rows < 0 || cols < 0 || (rows && static_cast<std::uint64_t>(cols) > (bytes_.size() - pos_) / rows))
        throw Error("message from another rank: bad matrix size");
      if constexpr (T::SizeAtCompileTime == Eigen::Dynamic) v.resize(rows, cols);
      else if (rows != v.rows() || cols != v.cols()) throw Error("message from another rank: bad matrix size");
      raw(v.data(), sizeof(typename T::Scalar) * v.size());
    } else if constexpr (requires { v.coeffs().data(); }) {
      get(v.coeffs());
    } else if constexpr (requires { v.matrix().data(); }) {
      get(v.matrix());
    } else if constexpr (requires { v.has_value(); }) {
      bool has = false;
      get(has);
      if (has) get(v.emplace());
      else v.reset();
    } else if constexpr (requires { v.begin(); v.size(); }) {
      const std::size_t n = count();
      if constexpr (requires { v.resize(n); }) v.resize(n);
      else if (n != v.size()) throw Error("message from another rank: bad array size");
      for (auto& e : v) get(e);
    } else {
      visit(*this, v);
    }
  }
  const std::string& bytes_;
  std::size_t pos_ = 0;
};

}  // namespace tg
