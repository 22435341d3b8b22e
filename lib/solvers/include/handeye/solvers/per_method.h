// PerMethod<T>: one method family's options or diagnostics, held by value inside the shared
// SolverOptions and HandEyeResult while T itself is declared in that family's own header
// (fixed_point_options.h, reprojection_options.h, ...). Only the code that reads or writes a T
// includes its header, so a change to one family's options or diagnostics recompiles that family
// and its users, not every file that passes options or results around.
//
//   options.fixed_point->depth_sigma_at_1m_m = 0.02;    // creates T{} on first write
//   const FixedPointOptions& fp = *options.fixed_point;  // T{} (the defaults) when never written
//   if (result.fixed_point.has_value()) ...             // the method filled its diagnostics
//
// Copies are deep (a copy of SolverOptions owns its own T), as for a plain member.
#pragma once

#include <utility>

namespace handeye {

template <typename T>
class PerMethod {
 public:
  PerMethod() = default;
  PerMethod(const PerMethod& other) : ops_(other.ops_) {
    if (other.value_) value_ = ops_.copy(other.value_);
  }
  PerMethod(PerMethod&& other) noexcept : value_(other.value_), ops_(other.ops_) {
    other.value_ = nullptr;
  }
  PerMethod& operator=(const PerMethod& other) {
    if (this != &other) {
      PerMethod copy(other);
      swap(copy);
    }
    return *this;
  }
  PerMethod& operator=(PerMethod&& other) noexcept {
    swap(other);
    return *this;
  }
  ~PerMethod() {
    if (value_) ops_.destroy(value_);
  }

  // The following need T complete: include its header where they are used.
  PerMethod(const T& value) { emplace(value); }  // NOLINT: implicit, like an assignment of T
  PerMethod& operator=(const T& value) {
    emplace(value);
    return *this;
  }
  bool has_value() const { return value_ != nullptr; }
  // The value, or the defaults T{} when none was set.
  const T& get() const {
    static const T kDefaults{};
    return value_ ? *static_cast<const T*>(value_) : kDefaults;
  }
  // The value, created as T{} when none was set.
  T& mutable_get() {
    if (!value_) emplace(T{});
    return *static_cast<T*>(value_);
  }
  const T& operator*() const { return get(); }
  const T* operator->() const { return &get(); }
  T& operator*() { return mutable_get(); }
  T* operator->() { return &mutable_get(); }
  void reset() {
    if (value_) ops_.destroy(value_);
    value_ = nullptr;
  }

 private:
  struct Ops {
    void* (*copy)(const void*) = nullptr;
    void (*destroy)(void*) = nullptr;
  };
  void emplace(const T& value) {
    reset();
    ops_.copy = [](const void* p) -> void* { return new T(*static_cast<const T*>(p)); };
    ops_.destroy = [](void* p) { delete static_cast<T*>(p); };
    value_ = new T(value);
  }
  void swap(PerMethod& other) noexcept {
    std::swap(value_, other.value_);
    std::swap(ops_, other.ops_);
  }

  void* value_ = nullptr;
  Ops ops_;
};

}  // namespace handeye
