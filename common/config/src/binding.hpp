// Bindings: how each key of a schema table reads into the C++ field it fills, and writes it back.
// A Field is a lens from a file's struct (Scenario, AircraftModel, ServicesConfig, ...) to one of
// its members, through sections, list entries and named sections (the Indices a Value carries); a
// table attaches one to a key with Key::to (as written), Key::to_rad (a key in degrees, a field in
// radians) or Key::to_degrees (both in degrees). The loaders, the campaign's dispersions and its
// written scenario trees all go through these. Internal to fcs_config (and fcs_campaign).
#pragma once

#include "fcs/config/schema.hpp"
#include "fcs/types.hpp"
#include "validate.hpp"

#include <Eigen/Dense>
#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <typeinfo>
#include <utility>
#include <vector>

namespace fcs::config::schema {

struct Binding {
  virtual ~Binding() = default;
  // What a number read from the file is multiplied by to fill its field (kRadPerDeg: to_rad).
  virtual double scale() const { return 1.0; }
};

}  // namespace fcs::config::schema

namespace fcs::config::detail {

// ---------------------------------------------------------------- fields

template <class T>
struct IsEigen : std::is_base_of<Eigen::DenseBase<T>, T> {};

// A list a kList key sizes: a container with resize (not a string).
template <class T, class = void>
struct IsList : std::false_type {};
template <class T>
struct IsList<T, std::void_t<decltype(std::declval<T&>().resize(std::size_t{}))>>
    : std::bool_constant<!std::is_same_v<T, std::string> && !IsEigen<T>::value> {};

// Entry i of an array-like (Eigen vector, std::array, std::vector); a bad index is a table bug.
template <class C>
auto& element(C& c, std::size_t i) {
  if (i >= static_cast<std::size_t>(c.size())) throw std::logic_error("config binding: index out of range");
  if constexpr (IsEigen<std::remove_const_t<C>>::value) {
    return c(static_cast<Eigen::Index>(i));
  } else {
    return c[i];
  }
}

template <class C>
using ElementOf = std::decay_t<decltype(element(std::declval<C&>(), 0))>;

// A lens from Root to a T inside it: modify runs a function on the T (a member reached through
// list entries picked by the Indices), get reads it.
template <class Root, class T>
struct Field {
  using Apply = std::function<void(T&)>;
  std::function<void(Root&, const Indices&, const Apply&)> modify;
  std::function<const T&(const Root&, const Indices&)> get;

  void set(Root& root, const Indices& at, T value) const {
    modify(root, at, [&value](T& t) { t = std::move(value); });
  }

  // (Templates on U = T, so that a Field of a scalar instantiates none of these.)
  template <class M, class U = T>
  Field<Root, M> then(M U::*member) const {
    return {[outer = modify, member](Root& r, const Indices& at, const std::function<void(M&)>& f) {
              outer(r, at, [&](T& t) { f(t.*member); });
            },
            [outer = get, member](const Root& r, const Indices& at) -> const M& { return outer(r, at).*member; }};
  }
  // Entry `i` of this array-like field.
  template <class U = T>
  Field<Root, ElementOf<U>> item(std::size_t i) const {
    using E = ElementOf<U>;
    return {[outer = modify, i](Root& r, const Indices& at, const std::function<void(E&)>& f) {
              outer(r, at, [&](T& t) { f(element(t, i)); });
            },
            [outer = get, i](const Root& r, const Indices& at) -> const E& { return element(outer(r, at), i); }};
  }
  // The entry of this list (or per-name array) that index `level` of the Indices picks.
  template <class U = T>
  Field<Root, ElementOf<U>> entry(std::size_t level) const {
    using E = ElementOf<U>;
    return {[outer = modify, level](Root& r, const Indices& at, const std::function<void(E&)>& f) {
              outer(r, at, [&](T& t) { f(element(t, at.at(level))); });
            },
            [outer = get, level](const Root& r, const Indices& at) -> const E& {
              return element(outer(r, at), at.at(level));
            }};
  }
};

// A member of the root struct.
template <class Root, class T>
Field<Root, T> field(T Root::*member) {
  return {[member](Root& r, const Indices&, const std::function<void(T&)>& f) { f(r.*member); },
          [member](const Root& r, const Indices&) -> const T& { return r.*member; }};
}

// A value the root keeps behind an accessor: read by get, modified on a copy put back by put
// (ReferenceProfile's steps).
template <class Root, class T>
Field<Root, T> lens(std::function<const T&(const Root&)> get, std::function<void(Root&, T)> put) {
  return {[get, put](Root& r, const Indices&, const std::function<void(T&)>& f) {
            T copy = get(r);
            f(copy);
            put(r, std::move(copy));
          },
          [get](const Root& r, const Indices&) -> const T& { return get(r); }};
}

// ---------------------------------------------------------------- bindings

// What a key does with the Root of its file.
template <class Root>
struct Bound : schema::Binding {
  // The validated value into its field (`all`: the document's values, for messages and paths).
  virtual void read(Root& root, const Value& v, const Values& all) const = 0;
  // The field as the file would say it, in the key's unit (a converted number exactly so only
  // when the conversion is).
  virtual YAML::Node write(const Root& root, const Indices& at) const = 0;
  // One number of a number, vector or matrix key (entry {}, {i} or {row, col}), in the key's unit:
  // set as the loader would read it, and read back (exact without conversion).
  virtual void set_number(Root&, const Indices&, const std::vector<std::size_t>&, double) const {
    throw std::logic_error("config binding: not a number key");
  }
  virtual double number(const Root&, const Indices&, const std::vector<std::size_t>&) const {
    throw std::logic_error("config binding: not a number key");
  }
  // A list key: its entries.
  virtual std::size_t size(const Root&, const Indices&) const {
    throw std::logic_error("config binding: not a list key");
  }
};

// A key that names a preset file: its keys bind to the preset's own struct inside Root.
template <class Root>
struct PresetBound : Bound<Root> {
  virtual schema::FileKind kind() const = 0;
  // `key` (a key of the preset's schema, at key_at) on the preset's struct in root.
  virtual void set_number_in(Root& root, const Indices& at, const schema::Key& key, const Indices& key_at,
                             const std::vector<std::size_t>& entry, double x) const = 0;
  virtual double number_in(const Root& root, const Indices& at, const schema::Key& key, const Indices& key_at,
                           const std::vector<std::size_t>& entry) const = 0;
  virtual YAML::Node write_in(const Root& root, const Indices& at, const schema::Key& key,
                              const Indices& key_at) const = 0;
  // `key` read from a validated value into the preset's struct, as the preset's loader reads it.
  virtual void read_in(Root& root, const Indices& at, const schema::Key& key, const Value& v,
                       const Values& all) const = 0;
  // A list key of the preset: its entries.
  virtual std::size_t size_in(const Root& root, const Indices& at, const schema::Key& key,
                              const Indices& key_at) const = 0;
};

// The binding of `key` into a Root; a key bound to another struct is a table bug.
template <class Root>
const Bound<Root>& bound(const schema::Key& key) {
  const auto* b = dynamic_cast<const Bound<Root>*>(key.binding.get());
  if (b == nullptr) throw std::logic_error("config key '" + key.path + "' does not bind into " + typeid(Root).name());
  return *b;
}

// Reads every validated value with a binding into root, in the order they were validated.
template <class Root>
void read_values(const Values& values, Root& root) {
  for (const std::string& path : values.order()) {
    const Value& v = values.at(path);
    if (v.key->binding != nullptr) bound<Root>(*v.key).read(root, v, values);
  }
}

// The validated values read into a new Root.
template <class Root>
Root read_as(const Values& values) {
  Root root{};
  read_values(values, root);
  return root;
}

template <class Root, class T>
class NumberBinding final : public Bound<Root> {
 public:
  NumberBinding(Field<Root, T> f, double scale, const schema::Key& k) : f_(std::move(f)), scale_(scale), key_(k.path) {}
  double scale() const override { return scale_; }
  void read(Root& root, const Value& v, const Values&) const override { put(root, v.at, v.number); }
  YAML::Node write(const Root& root, const Indices& at) const override {
    const T& t = f_.get(root, at);
    if constexpr (std::is_same_v<T, std::optional<double>>) {
      return t ? YAML::Node(shortest(*t / scale_)) : YAML::Node();
    } else {
      return YAML::Node(shortest(static_cast<double>(t) / scale_));
    }
  }
  void set_number(Root& root, const Indices& at, const std::vector<std::size_t>& entry, double x) const override {
    if (!entry.empty()) throw std::logic_error("config key '" + key_ + "' has no entries");
    put(root, at, x);
  }
  double number(const Root& root, const Indices& at, const std::vector<std::size_t>& entry) const override {
    if (!entry.empty()) throw std::logic_error("config key '" + key_ + "' has no entries");
    const T& t = f_.get(root, at);
    if constexpr (std::is_same_v<T, std::optional<double>>) {
      return t.value() / scale_;
    } else {
      return static_cast<double>(t) / scale_;
    }
  }

 private:
  void put(Root& root, const Indices& at, double x) const {
    if constexpr (std::is_same_v<T, std::optional<double>>) {
      f_.set(root, at, x * scale_);
    } else {
      f_.set(root, at, static_cast<T>(x * scale_));
    }
  }
  Field<Root, T> f_;
  double scale_;
  std::string key_;
};

template <class Root, class T>
class WholeBinding final : public Bound<Root> {
 public:
  explicit WholeBinding(Field<Root, T> f) : f_(std::move(f)) {}
  void read(Root& root, const Value& v, const Values&) const override { f_.set(root, v.at, static_cast<T>(v.integer)); }
  YAML::Node write(const Root& root, const Indices& at) const override {
    return YAML::Node(std::to_string(f_.get(root, at)));
  }

 private:
  Field<Root, T> f_;
};

template <class Root>
class FlagBinding final : public Bound<Root> {
 public:
  explicit FlagBinding(Field<Root, bool> f) : f_(std::move(f)) {}
  void read(Root& root, const Value& v, const Values&) const override { f_.set(root, v.at, v.flag); }
  YAML::Node write(const Root& root, const Indices& at) const override {
    return YAML::Node(f_.get(root, at) ? "true" : "false");
  }

 private:
  Field<Root, bool> f_;
};

template <class Root>
class TextBinding final : public Bound<Root> {
 public:
  explicit TextBinding(Field<Root, std::string> f) : f_(std::move(f)) {}
  void read(Root& root, const Value& v, const Values&) const override { f_.set(root, v.at, v.text); }
  YAML::Node write(const Root& root, const Indices& at) const override { return YAML::Node(f_.get(root, at)); }

 private:
  Field<Root, std::string> f_;
};

// kEnum: the key's names stand for its enum_values (an enum, or an index such as a surface's).
template <class Root, class E>
class ChoiceBinding final : public Bound<Root> {
 public:
  ChoiceBinding(Field<Root, E> f, const schema::Key& k) : f_(std::move(f)), names_(k.values), values_(k.enum_values) {
    if (names_.size() != values_.size()) throw std::logic_error("config key '" + k.path + "': names without values");
  }
  void read(Root& root, const Value& v, const Values&) const override {
    for (std::size_t i = 0; i < names_.size(); ++i) {
      if (names_[i] == v.text) {
        f_.set(root, v.at, static_cast<E>(values_[i]));
        return;
      }
    }
    throw std::logic_error("config key '" + v.path + "': '" + v.text + "' validated but not bound");
  }
  YAML::Node write(const Root& root, const Indices& at) const override {
    const int value = static_cast<int>(f_.get(root, at));
    for (std::size_t i = 0; i < values_.size(); ++i) {
      if (values_[i] == value) return YAML::Node(names_[i]);
    }
    throw std::logic_error("config binding: a value without a name");
  }

 private:
  Field<Root, E> f_;
  std::vector<std::string> names_;
  std::vector<int> values_;
};

// kVector and kMatrix (entries row by row) into an Eigen vector or matrix.
template <class Root, class M>
class EntriesBinding final : public Bound<Root> {
 public:
  EntriesBinding(Field<Root, M> f, double scale, const schema::Key& k)
      : f_(std::move(f)),
        scale_(scale),
        matrix_(k.type == schema::Type::kMatrix),
        path_(k.path),
        rows_(k.rows),
        cols_(k.cols) {}
  double scale() const override { return scale_; }
  void read(Root& root, const Value& v, const Values&) const override {
    f_.modify(root, v.at, [&](M& m) {
      if (static_cast<std::size_t>(m.size()) != v.numbers.size()) throw std::logic_error(v.path + ": another shape");
      for (Eigen::Index r = 0; r < m.rows(); ++r) {
        for (Eigen::Index c = 0; c < m.cols(); ++c)
          m(r, c) = v.numbers[static_cast<std::size_t>(r * m.cols() + c)] * scale_;
      }
    });
  }
  YAML::Node write(const Root& root, const Indices& at) const override {
    const M& m = f_.get(root, at);
    YAML::Node out(YAML::NodeType::Sequence);
    for (Eigen::Index r = 0; r < m.rows(); ++r) {
      if (!matrix_) {
        out.push_back(shortest(m(r, 0) / scale_));
        continue;
      }
      YAML::Node row(YAML::NodeType::Sequence);
      for (Eigen::Index c = 0; c < m.cols(); ++c) row.push_back(shortest(m(r, c) / scale_));
      out.push_back(row);
    }
    return out;
  }
  void set_number(Root& root, const Indices& at, const std::vector<std::size_t>& entry, double x) const override {
    const auto rc = position(entry);
    f_.modify(root, at, [&](M& m) { m(rc.first, rc.second) = x * scale_; });
  }
  double number(const Root& root, const Indices& at, const std::vector<std::size_t>& entry) const override {
    const auto [r, c] = position(entry);
    return f_.get(root, at)(r, c) / scale_;
  }

 private:
  std::pair<Eigen::Index, Eigen::Index> position(const std::vector<std::size_t>& entry) const {
    if (entry.size() != (matrix_ ? 2u : 1u)) throw std::logic_error("config key '" + path_ + "': entry indices");
    const std::size_t r = entry[0], c = matrix_ ? entry[1] : 0;
    if (r >= (matrix_ ? rows_ : cols_) || (matrix_ && c >= cols_))
      throw std::logic_error("config key '" + path_ + "': entry out of range");
    return {static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c)};
  }
  Field<Root, M> f_;
  double scale_;
  bool matrix_;
  std::string path_;
  std::size_t rows_, cols_;
};

template <class Root>
class NamesBinding final : public Bound<Root> {
 public:
  explicit NamesBinding(Field<Root, std::vector<std::string>> f) : f_(std::move(f)) {}
  void read(Root& root, const Value& v, const Values&) const override { f_.set(root, v.at, v.names); }
  YAML::Node write(const Root& root, const Indices& at) const override {
    YAML::Node out(YAML::NodeType::Sequence);
    for (const std::string& n : f_.get(root, at)) out.push_back(n);
    return out;
  }

 private:
  Field<Root, std::vector<std::string>> f_;
};

// kList: the list sized to its entries, which their own keys fill.
template <class Root, class C>
class ListBinding final : public Bound<Root> {
 public:
  explicit ListBinding(Field<Root, C> f) : f_(std::move(f)) {}
  void read(Root& root, const Value& v, const Values&) const override {
    f_.modify(root, v.at, [&](C& c) { c.resize(v.count); });
  }
  YAML::Node write(const Root&, const Indices&) const override {
    throw std::logic_error("config binding: a list is written entry by entry");
  }
  std::size_t size(const Root& root, const Indices& at) const override { return f_.get(root, at).size(); }

 private:
  Field<Root, C> f_;
};

// kFile: the path as written, resolved against the file's directory; it must name a regular file.
template <class Root>
class FileBinding final : public Bound<Root> {
 public:
  FileBinding(Field<Root, std::string> f, const schema::Key& k) : f_(std::move(f)), what_(k.noun) {}
  void read(Root& root, const Value& v, const Values& all) const override {
    namespace fs = std::filesystem;
    const fs::path file = fs::path(all.doc().path()).parent_path() / v.text;
    const char* problem = !fs::exists(file) ? "no such file" : !fs::is_regular_file(file) ? "not a regular file" : "";
    if (*problem != '\0') {
      all.doc().fail_msg(
          v.path, "expected an existing " + what_ + ", got '" + v.text + "' (" + file.string() + ": " + problem + ")");
    }
    f_.set(root, v.at, file.lexically_normal().string());
  }
  YAML::Node write(const Root& root, const Indices& at) const override { return YAML::Node(f_.get(root, at)); }

 private:
  Field<Root, std::string> f_;
  std::string what_;
};

// <dir of the file>/../<directory>/<name>.yaml; an unknown name lists the ones that exist.
std::string preset_path(const Values& all, const Value& v);

// A kPreset key: the file it names loaded into a Sub of Root (load), and optionally the name and
// the path kept too.
template <class Root, class Sub>
struct PresetSpec {
  schema::FileKind kind;
  Field<Root, Sub> sub;
  std::function<Sub(const std::string& file, const std::string& name)> load;
  std::optional<Field<Root, std::string>> name_field;
  std::optional<Field<Root, std::string>> file_field;

  PresetSpec& named(Field<Root, std::string> f) {
    name_field = std::move(f);
    return *this;
  }
  PresetSpec& located(Field<Root, std::string> f) {
    file_field = std::move(f);
    return *this;
  }
};

template <class Root, class Sub>
PresetSpec<Root, Sub> preset_into(schema::FileKind kind, Field<Root, Sub> sub,
                                  std::function<Sub(const std::string&, const std::string&)> load) {
  return {kind, std::move(sub), std::move(load), std::nullopt, std::nullopt};
}

template <class Root, class Sub>
class PresetBinding final : public PresetBound<Root> {
 public:
  explicit PresetBinding(PresetSpec<Root, Sub> spec) : s_(std::move(spec)) {}
  schema::FileKind kind() const override { return s_.kind; }
  void read(Root& root, const Value& v, const Values& all) const override {
    const std::string file = preset_path(all, v);
    s_.sub.set(root, v.at, s_.load(file, v.text));
    if (s_.name_field) s_.name_field->set(root, v.at, v.text);
    if (s_.file_field) s_.file_field->set(root, v.at, file);
  }
  YAML::Node write(const Root& root, const Indices& at) const override {
    if (!s_.name_field) throw std::logic_error("config binding: this preset's name is not kept");
    return YAML::Node(s_.name_field->get(root, at));
  }
  void set_number_in(Root& root, const Indices& at, const schema::Key& key, const Indices& key_at,
                     const std::vector<std::size_t>& entry, double x) const override {
    s_.sub.modify(root, at, [&](Sub& sub) { bound<Sub>(key).set_number(sub, key_at, entry, x); });
  }
  double number_in(const Root& root, const Indices& at, const schema::Key& key, const Indices& key_at,
                   const std::vector<std::size_t>& entry) const override {
    return bound<Sub>(key).number(s_.sub.get(root, at), key_at, entry);
  }
  YAML::Node write_in(const Root& root, const Indices& at, const schema::Key& key,
                      const Indices& key_at) const override {
    return bound<Sub>(key).write(s_.sub.get(root, at), key_at);
  }
  void read_in(Root& root, const Indices& at, const schema::Key& key, const Value& v,
               const Values& all) const override {
    s_.sub.modify(root, at, [&](Sub& sub) { bound<Sub>(key).read(sub, v, all); });
  }
  std::size_t size_in(const Root& root, const Indices& at, const schema::Key& key,
                      const Indices& key_at) const override {
    return bound<Sub>(key).size(s_.sub.get(root, at), key_at);
  }

 private:
  PresetSpec<Root, Sub> s_;
};

enum class Conversion { kNone, kRad, kDegrees };

inline bool in_degrees(const schema::Key& k) { return k.unit == "deg" || k.unit == "deg/s"; }

template <class Root, class T>
std::shared_ptr<const schema::Binding> make_binding(const schema::Key& k, const Field<Root, T>& f, Conversion c) {
  using schema::Type;
  // A key in degrees says what its field is in, so that no conversion is forgotten.
  if (in_degrees(k) != (c != Conversion::kNone)) {
    throw std::logic_error("config key '" + k.path + "': " +
                           (in_degrees(k) ? "a key in degrees binds with to_rad or to_degrees"
                                          : "to_rad and to_degrees are for keys in degrees"));
  }
  const double scale = c == Conversion::kRad ? kRadPerDeg : 1.0;
  constexpr bool kReal = std::is_same_v<T, double> || std::is_same_v<T, std::optional<double>>;
  constexpr bool kWhole = std::is_integral_v<T> && !std::is_same_v<T, bool>;
  // For a given T, if constexpr leaves the cases that do not apply as a bare break.
  // NOLINTBEGIN(bugprone-branch-clone)
  // break.
  switch (k.type) {
    case Type::kNumber:
      if constexpr (kReal) return std::make_shared<NumberBinding<Root, T>>(f, scale, k);
      break;
    case Type::kInteger:
      if constexpr (kWhole) return std::make_shared<WholeBinding<Root, T>>(f);
      break;
    case Type::kBool:
      if constexpr (std::is_same_v<T, bool>) return std::make_shared<FlagBinding<Root>>(f);
      break;
    case Type::kString:
      if constexpr (std::is_same_v<T, std::string>) return std::make_shared<TextBinding<Root>>(f);
      break;
    case Type::kFile:
      if constexpr (std::is_same_v<T, std::string>) return std::make_shared<FileBinding<Root>>(f, k);
      break;
    case Type::kEnum:
      if constexpr (std::is_enum_v<T> || kWhole) return std::make_shared<ChoiceBinding<Root, T>>(f, k);
      break;
    case Type::kVector:
    case Type::kMatrix:
      if constexpr (IsEigen<T>::value) return std::make_shared<EntriesBinding<Root, T>>(f, scale, k);
      break;
    case Type::kNames:
      if constexpr (std::is_same_v<T, std::vector<std::string>>) return std::make_shared<NamesBinding<Root>>(f);
      break;
    case Type::kList:
      if constexpr (IsList<T>::value) return std::make_shared<ListBinding<Root, T>>(f);
      break;
    default:
      break;
  }
  // NOLINTEND(bugprone-branch-clone)
  throw std::logic_error("config key '" + k.path + "': its field does not fit the key's type");
}

template <class Root, class Sub>
std::shared_ptr<const schema::Binding> make_binding(const schema::Key& k, const PresetSpec<Root, Sub>& p, Conversion) {
  if (k.type != schema::Type::kPreset) throw std::logic_error("config key '" + k.path + "' is not a preset");
  return std::make_shared<PresetBinding<Root, Sub>>(p);
}

}  // namespace fcs::config::detail

namespace fcs::config::schema {

template <class F>
Key& Key::to(const F& f) {
  binding = detail::make_binding(*this, f, detail::Conversion::kNone);
  return *this;
}
template <class F>
Key& Key::to_rad(const F& f) {
  binding = detail::make_binding(*this, f, detail::Conversion::kRad);
  return *this;
}
template <class F>
Key& Key::to_degrees(const F& f) {
  binding = detail::make_binding(*this, f, detail::Conversion::kDegrees);
  return *this;
}

}  // namespace fcs::config::schema
