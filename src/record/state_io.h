// Exact binary state (checkpoints): every value as its bytes, so a double or
// a float reads back bit for bit. Host byte order and IEEE types: a state file
// is read by the build that wrote it, not exchanged between machines.
//
// A type is written by listing its fields once, for both directions:
//   template <class Archive> void serialize(Archive &a, Thing &t) { a(t.x, t.y, t.items); }
// Arithmetic values, enums, std::string, std::vector, std::pair, std::map and
// Vec2 need nothing.
#pragma once

#include <Eigen/Core>

#include <cstdint>
#include <cstring>
#include <map>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace rc {

template <class Archive> void serialize(Archive &a, Eigen::Vector2d &v) {
  a(v.x(), v.y());
}

namespace state_io_detail {
template <class T> struct IsVector : std::false_type {};
template <class T> struct IsVector<std::vector<T>> : std::true_type {};
template <class T> struct IsMap : std::false_type {};
template <class K, class V> struct IsMap<std::map<K, V>> : std::true_type {};
template <class T> struct IsPair : std::false_type {};
template <class A, class B> struct IsPair<std::pair<A, B>> : std::true_type {};
template <class T>
constexpr bool kPlain = std::is_arithmetic_v<T> || std::is_enum_v<T>; ///< written as its bytes
} // namespace state_io_detail

/// Appends values to a byte string.
class StateWriter {
public:
  template <class... T> void operator()(const T &...values) { (write(values), ...); }
  const std::string &bytes() const { return bytes_; }

private:
  template <class T> void write(const T &value) {
    using namespace state_io_detail;
    if constexpr (kPlain<T>) {
      bytes_.append(reinterpret_cast<const char *>(&value), sizeof value);
    } else if constexpr (std::is_same_v<T, std::string>) {
      write(std::uint64_t(value.size()));
      bytes_.append(value);
    } else if constexpr (IsVector<T>::value) {
      write(std::uint64_t(value.size()));
      if constexpr (kPlain<typename T::value_type>)
        bytes_.append(reinterpret_cast<const char *>(value.data()),
                      value.size() * sizeof(typename T::value_type));
      else
        for (const auto &item : value) write(item);
    } else if constexpr (IsMap<T>::value) {
      write(std::uint64_t(value.size()));
      for (const auto &[key, item] : value) (*this)(key, item);
    } else if constexpr (IsPair<T>::value) {
      (*this)(value.first, value.second);
    } else {
      serialize(*this, const_cast<T &>(value)); // serialize only reads when writing
    }
  }
  std::string bytes_;
};

/// Reads values back in the order they were written. Throws std::runtime_error
/// naming the source when the bytes run out or a count cannot be right.
class StateReader {
public:
  StateReader(const std::string &bytes, std::string source)
      : bytes_(bytes), source_(std::move(source)) {}
  template <class... T> void operator()(T &...values) { (read(values), ...); }
  template <class T> T get() {
    T value{};
    read(value);
    return value;
  }
  bool atEnd() const { return position_ == bytes_.size(); }
  const std::string &source() const { return source_; }

private:
  void take(void *out, std::size_t size) {
    if (size > bytes_.size() - position_)
      throw std::runtime_error(source_ + ": truncated state (needs " + std::to_string(size) +
                               " bytes at byte " + std::to_string(position_) + " of " +
                               std::to_string(bytes_.size()) + ")");
    std::memcpy(out, bytes_.data() + position_, size);
    position_ += size;
  }
  std::size_t count(std::size_t min_item_size) {
    const auto n = get<std::uint64_t>();
    if (n > (bytes_.size() - position_) / std::max<std::size_t>(min_item_size, 1))
      throw std::runtime_error(source_ + ": corrupt state (a count of " + std::to_string(n) +
                               " at byte " + std::to_string(position_) + ")");
    return std::size_t(n);
  }
  template <class T> void read(T &value) {
    using namespace state_io_detail;
    if constexpr (kPlain<T>) {
      take(&value, sizeof value);
    } else if constexpr (std::is_same_v<T, std::string>) {
      value.resize(count(1));
      take(value.data(), value.size());
    } else if constexpr (IsVector<T>::value) {
      using Item = typename T::value_type;
      if constexpr (kPlain<Item>) {
        value.resize(count(sizeof(Item)));
        take(value.data(), value.size() * sizeof(Item));
      } else {
        value.resize(count(1));
        for (auto &item : value) read(item);
      }
    } else if constexpr (IsMap<T>::value) {
      value.clear();
      const std::size_t n = count(1);
      for (std::size_t i = 0; i < n; ++i) {
        std::pair<typename T::key_type, typename T::mapped_type> item;
        read(item);
        value.insert(std::move(item));
      }
    } else if constexpr (IsPair<T>::value) {
      (*this)(value.first, value.second);
    } else {
      serialize(*this, value);
    }
  }
  const std::string &bytes_;
  std::string source_;
  std::size_t position_ = 0;
};

} // namespace rc
