#pragma once
// Option schemas: each option struct's fields listed once (style.md §4), in
// the spirit of colmap's OptionManager.
//
// For an option struct T, one OptionList<T> names every field with its
// config key, its member pointer (the type and the default come from the
// struct's default member initialiser), its range and a one-line doc with
// units. From that one list come the reading of a config section (absent
// keys keep their defaults, parse errors name file:line and key), the strict
// unknown-key check, the range checks (CheckGt & co.'s messages), the
// params JSON (ToJson) and the rows of `comand config` (docs/config.md).
//
//   const OptionList<ClustersOptions>& ClustersOptionFields() {
//     using O = ClustersOptions;
//     static const OptionList<O> list = OptionList<O>()
//         .Embed(&O::kmeans, KMeansOptionFields())  // k, n_init, ... here
//         .Add(COMAND_OPTION(O, features, "what is clustered")
//                  .OneOf({"afb", "afb_phase", "pca_raw", "mean_std"}))
//         .Add(COMAND_OPTION(O, perplexity, "t-SNE perplexity").Gt(1));
//     return list;
//   }
//
// Keys equal the field names by construction (COMAND_OPTION stringifies the
// member); COMAND_OPTION_KEY documents the exceptions (matching's
// `flann_trees` for MatchOptions::trees). COMAND_NOT_KEY lists a field that
// is not a key (set from the data or from another section) so that the list
// still names every member: tests compare NumMembers() with the struct's
// AggregateArity<T>(), and a new field missing from the list fails them.
//
// Params JSON: a field's entry is its key; the fields of a struct embedded
// with a JSON object name (EmbedAs) sit in that object under their field
// names; a sub-section (`ingest.bvh`) is an object named after it. Derived
// entries (ingest's `root` is "" for the synthetic source) are a small
// Params() hook next to the list. Cross-field rules stay in the struct's
// Check(), after CheckRanges().

#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "pipeline/core/config.h"
#include "pipeline/core/json_io.h"

namespace comand {

// One row of `comand config`: a config key of a section.
struct OptionDoc {
  std::string section;        // "ingest.bvh"; "" for the top-level globals
  std::string key;            // "scale"
  std::string type;           // bool, int, int64, uint64, double, string,
                              // list of double|int|string
  std::string default_value;  // JSON text of the default: 0.01, "bandai"
  std::string range;          // "> 0", ">= 3, odd", "a | b", "" for any
  std::string doc;            // one line, with units
};

// A documentation-rows function for StageSpec::docs: no keys of its own.
inline std::vector<OptionDoc> NoOptionDocs() { return {}; }

namespace options_internal {

template <typename M>
const char* TypeName();

std::string DefaultText(const Json& value);
// "must be odd (note), got v" / "must be < b, got v" (CheckGt's format).
void CheckOdd(const ConfigNode& node,
              const std::string& key,
              int64_t value,
              const std::string& note);
void CheckLt(const ConfigNode& node,
             const std::string& key,
             double value,
             double bound);
std::string Number(double value);  // as CheckGt prints bounds

// One range rule of a field.
struct Rule {
  enum Kind { kGt, kGe, kLt, kLe, kOneOf, kOdd } kind;
  double bound = 0;
  std::vector<std::string> allowed;  // kOneOf
  std::string note;                  // kOdd: "(a centred window)"
  std::string Text() const;
};

}  // namespace options_internal

template <typename T>
class OptionField;

// The field `member` of T with its config key (not a key: is_key false).
template <typename T, typename M>
OptionField<T> Option(M T::*member,
                      const char* name,
                      std::string key,
                      const char* doc,
                      bool is_key = true);

// One field of T, type-erased; built by Option() / COMAND_OPTION.
template <typename T>
class OptionField {
 public:
  // Chainable range rules, checked in the order given (CheckGt & co.).
  OptionField Gt(double bound) const {
    return With({Rule::kGt, bound, {}, ""});
  }
  OptionField Ge(double bound) const {
    return With({Rule::kGe, bound, {}, ""});
  }
  OptionField Lt(double bound) const {
    return With({Rule::kLt, bound, {}, ""});
  }
  OptionField Le(double bound) const {
    return With({Rule::kLe, bound, {}, ""});
  }
  OptionField OneOf(std::vector<std::string> allowed) const {
    return With({Rule::kOneOf, 0, std::move(allowed), ""});
  }
  // "must be odd (note), got 40".
  OptionField Odd(const std::string& note = "") const {
    return With({Rule::kOdd, 0, {}, note.empty() ? "" : " (" + note + ")"});
  }
  // A rule the struct's Check() enforces, for the docs only ("<= lr").
  OptionField Documented(const std::string& rule) const {
    OptionField f = *this;
    f.extra_range_ = rule;
    return f;
  }
  // Not part of the params JSON (does not change the outputs).
  OptionField NotParam() const {
    OptionField f = *this;
    f.in_params_ = false;
    return f;
  }
  // A not-key field that is part of the params JSON (set by the reader).
  OptionField InParams() const {
    OptionField f = *this;
    f.in_params_ = true;
    return f;
  }

  const std::string& name() const { return name_; }
  const std::string& key() const { return key_; }
  bool is_key() const { return is_key_; }
  bool in_params() const { return in_params_; }
  const std::string& doc() const { return doc_; }
  std::string RangeText() const;
  // The field's value as JSON.
  Json Value(const T& options) const { return get_json_(options); }

  // Internal (OptionList).
  void Read(const ConfigNode& node, T* options) const {
    if (is_key_) read_(node, key_, options);
  }
  void CheckRanges(const ConfigNode& node, const T& options) const;
  void AddParams(const T& options, Json* json) const {
    if (!in_params_) return;
    Json* target = json;
    for (size_t i = 0; i + 1 < json_path_.size(); ++i)
      target = &(*target)[json_path_[i]];
    (*target)[json_path_.back()] = get_json_(options);
  }
  OptionDoc Doc(const std::string& section, const T& defaults) const {
    return {section,
            key_,
            type_,
            options_internal::DefaultText(get_json_(defaults)),
            RangeText(),
            doc_};
  }

  // A field of T for the field `f` of a member S T::*member (Embed).
  template <typename S>
  static OptionField Lift(const OptionField<S>& f,
                          S T::*member,
                          const std::string& json_object);

  template <typename U, typename M>
  friend OptionField<U> Option(M U::*member,
                               const char* name,
                               std::string key,
                               const char* doc,
                               bool is_key);
  template <typename U>
  friend class OptionField;

 private:
  using Rule = options_internal::Rule;
  OptionField With(Rule rule) const {
    OptionField f = *this;
    f.rules_.push_back(std::move(rule));
    return f;
  }

  std::string name_, key_, doc_, type_, extra_range_;
  std::vector<std::string> json_path_;  // {key} or {object, name}
  bool is_key_ = true, in_params_ = true;
  std::vector<Rule> rules_;
  std::function<void(const ConfigNode&, const std::string&, T*)> read_;
  std::function<Json(const T&)> get_json_;
  std::function<double(const T&)> get_number_;       // numbers and bools
  std::function<std::string(const T&)> get_string_;  // strings
};

template <typename T, typename M>
OptionField<T> Option(M T::*member,
                      const char* name,
                      std::string key,
                      const char* doc,
                      bool is_key) {
  OptionField<T> f;
  f.name_ = name;
  f.key_ = std::move(key);
  f.doc_ = doc;
  f.type_ = options_internal::TypeName<M>();
  f.json_path_ = {f.key_};
  f.is_key_ = is_key;
  f.in_params_ = is_key;
  f.read_ = [member](const ConfigNode& node, const std::string& key, T* o) {
    node.Read(key, &(o->*member));
  };
  f.get_json_ = [member](const T& o) { return Json(o.*member); };
  if constexpr (std::is_arithmetic_v<M>) {
    f.get_number_ = [member](const T& o) {
      return static_cast<double>(o.*member);
    };
  }
  if constexpr (std::is_same_v<M, std::string>) {
    f.get_string_ = [member](const T& o) { return o.*member; };
  }
  return f;
}

// key == field name, by construction.
#define COMAND_OPTION(T, field, doc) \
  ::comand::Option(&T::field, #field, #field, doc)
// A documented exception: the key differs from the field name.
#define COMAND_OPTION_KEY(T, field, key, doc) \
  ::comand::Option(&T::field, #field, key, doc)
// A member that is not a key (from the data or another section).
#define COMAND_NOT_KEY(T, field, doc) \
  ::comand::Option(&T::field, #field, #field, doc, false)

// The one list of T's fields.
template <typename T>
class OptionList {
 public:
  // A member of T (one struct member).
  OptionList Add(OptionField<T> field) const {
    OptionList l = *this;
    l.fields_.push_back(std::move(field));
    ++l.num_members_;
    return l;
  }
  // A member S T::*member whose keys sit in T's own section; their params
  // entries are flat (their keys).
  template <typename S>
  OptionList Embed(S T::*member, const OptionList<S>& sub) const {
    return EmbedAs(member, sub, "");
  }
  // The same with the params entries in the JSON object `json_object`,
  // under their field names (evaluate's "multiaction": {"enabled": ...}).
  template <typename S>
  OptionList EmbedAs(S T::*member,
                     const OptionList<S>& sub,
                     const std::string& json_object) const;
  // A member read from the sub-section `name` (ingest.bvh): its keys, unknown
  // keys, checks and params object are the sub-list's.
  template <typename S>
  OptionList Section(const char* name,
                     S T::*member,
                     const OptionList<S>& sub) const;
  // Fills not-key fields after reading, before the checks (pae's
  // window_seconds from window_length).
  OptionList Derive(std::function<void(T*)> derive) const {
    OptionList l = *this;
    l.derive_ = std::move(derive);
    return l;
  }
  // The struct's own check (CheckRanges plus cross-field rules) that Read
  // runs; default CheckRanges only.
  OptionList Checked(
      std::function<void(const T&, const ConfigNode&)> check) const {
    OptionList l = *this;
    l.check_ = std::move(check);
    return l;
  }
  // Derived params entries, applied to ToJson's object.
  OptionList Params(std::function<void(const T&, Json*)> params) const {
    OptionList l = *this;
    l.params_ = std::move(params);
    return l;
  }

  // Reads `node` (absent keys keep their defaults), rejects unknown keys
  // unless `reject_unknown` is false (keys of a larger section), derives,
  // checks, then reads each sub-section.
  void Read(const ConfigNode& node, T* options, bool reject_unknown) const {
    for (const auto& f : fields_) f.Read(node, options);
    if (reject_unknown) node.RejectUnknownKeys(Keys());
    if (derive_) derive_(options);
    if (check_) {
      check_(*options, node);
    } else {
      CheckRanges(*options, node);
    }
    for (const auto& s : sections_) s.read(node, options);
  }
  T Read(const ConfigNode& node, bool reject_unknown = true) const {
    T options;
    Read(node, &options, reject_unknown);
    return options;
  }
  // The range rules of every field in list order (their config lines).
  void CheckRanges(const T& options, const ConfigNode& node) const {
    for (const auto& f : fields_) f.CheckRanges(node, options);
  }
  // The params JSON; `by_name`: entries under the field names (an embedded
  // struct's own JSON object).
  Json ToJson(const T& options, bool by_name = false) const {
    Json json = Json::object();
    for (const auto& f : fields_) {
      if (!by_name) {
        f.AddParams(options, &json);
      } else if (f.in_params()) {
        json[f.name()] = f.Value(options);
      }
    }
    for (const auto& s : sections_) json[s.name] = s.to_json(options);
    if (params_) params_(options, &json);
    return json;
  }
  // The documentation rows of `section` (sub-sections: "section.name").
  std::vector<OptionDoc> Docs(const std::string& section) const {
    const T defaults{};
    std::vector<OptionDoc> rows;
    for (const auto& f : fields_)
      if (f.is_key()) rows.push_back(f.Doc(section, defaults));
    for (const auto& s : sections_) {
      const auto sub =
          s.docs(section.empty() ? s.name : section + "." + s.name);
      rows.insert(rows.end(), sub.begin(), sub.end());
    }
    return rows;
  }
  // The config keys of the section, sub-section names last.
  std::vector<std::string> Keys() const {
    std::vector<std::string> keys;
    for (const auto& f : fields_)
      if (f.is_key()) keys.push_back(f.key());
    for (const auto& s : sections_) keys.push_back(s.name);
    return keys;
  }
  // Members of T the list names (an embedded struct or a sub-section is
  // one): equal to AggregateArity<T>() when the list is complete.
  size_t NumMembers() const { return num_members_; }
  const std::vector<OptionField<T>>& fields() const { return fields_; }

 private:
  struct SubSection {
    std::string name;
    std::function<void(const ConfigNode&, T*)> read;
    std::function<Json(const T&)> to_json;
    std::function<std::vector<OptionDoc>(const std::string&)> docs;
  };
  std::vector<OptionField<T>> fields_;
  std::vector<SubSection> sections_;
  std::function<void(T*)> derive_;
  std::function<void(const T&, const ConfigNode&)> check_;
  std::function<void(const T&, Json*)> params_;
  size_t num_members_ = 0;
};

// ---------------------------------------------------------------- arity

namespace options_internal {
struct AnyMember {
  template <typename U>
  operator U() const;  // never defined: only in unevaluated contexts
};
template <typename T, typename... A>
constexpr auto BraceInitialisable(int)
    -> decltype(T{std::declval<A>()...}, std::true_type{});
template <typename T, typename... A>
constexpr std::false_type BraceInitialisable(...);
template <typename T, typename... A>
constexpr size_t Arity() {
  if constexpr (decltype(BraceInitialisable<T, A..., AnyMember>(0))::value) {
    return Arity<T, A..., AnyMember>();
  } else {
    return sizeof...(A);
  }
}
}  // namespace options_internal

// The number of data members of the aggregate T (C++17: the longest brace
// initialiser T{...} accepts, each element convertible to anything).
template <typename T>
constexpr size_t AggregateArity() {
  static_assert(std::is_aggregate_v<T>, "option structs are aggregates");
  return options_internal::Arity<T>();
}

// ---------------------------------------------------------------- inline

template <typename T>
std::string OptionField<T>::RangeText() const {
  std::string text;
  for (const Rule& r : rules_) text += (text.empty() ? "" : ", ") + r.Text();
  if (!extra_range_.empty()) text += (text.empty() ? "" : "; ") + extra_range_;
  return text;
}

template <typename T>
void OptionField<T>::CheckRanges(const ConfigNode& node,
                                 const T& options) const {
  for (const Rule& r : rules_) {
    switch (r.kind) {
      case Rule::kGt:
        CheckGt(node, key_, get_number_(options), r.bound);
        break;
      case Rule::kGe:
        CheckGe(node, key_, get_number_(options), r.bound);
        break;
      case Rule::kLt:
        options_internal::CheckLt(node, key_, get_number_(options), r.bound);
        break;
      case Rule::kLe:
        CheckLe(node, key_, get_number_(options), r.bound);
        break;
      case Rule::kOneOf:
        CheckOneOf(node, key_, get_string_(options), r.allowed);
        break;
      case Rule::kOdd:
        options_internal::CheckOdd(
            node, key_, static_cast<int64_t>(get_number_(options)), r.note);
        break;
    }
  }
}

template <typename T>
template <typename S>
OptionField<T> OptionField<T>::Lift(const OptionField<S>& f,
                                    S T::*member,
                                    const std::string& json_object) {
  OptionField<T> l;
  l.name_ = f.name_;
  l.key_ = f.key_;
  l.doc_ = f.doc_;
  l.type_ = f.type_;
  l.extra_range_ = f.extra_range_;
  l.json_path_ = json_object.empty()
                     ? f.json_path_
                     : std::vector<std::string>{json_object, f.name_};
  l.is_key_ = f.is_key_;
  l.in_params_ = f.in_params_;
  l.rules_ = f.rules_;
  l.read_ = [r = f.read_, member](const ConfigNode& node,
                                  const std::string& key,
                                  T* o) { r(node, key, &(o->*member)); };
  l.get_json_ = [g = f.get_json_, member](const T& o) { return g(o.*member); };
  if (f.get_number_) {
    l.get_number_ = [g = f.get_number_, member](const T& o) {
      return g(o.*member);
    };
  }
  if (f.get_string_) {
    l.get_string_ = [g = f.get_string_, member](const T& o) {
      return g(o.*member);
    };
  }
  return l;
}

template <typename T>
template <typename S>
OptionList<T> OptionList<T>::EmbedAs(S T::*member,
                                     const OptionList<S>& sub,
                                     const std::string& json_object) const {
  OptionList l = *this;
  for (const auto& f : sub.fields())
    l.fields_.push_back(OptionField<T>::Lift(f, member, json_object));
  ++l.num_members_;
  return l;
}

template <typename T>
template <typename S>
OptionList<T> OptionList<T>::Section(const char* name,
                                     S T::*member,
                                     const OptionList<S>& sub) const {
  OptionList l = *this;
  const std::string n = name;
  auto shared = std::make_shared<const OptionList<S>>(sub);
  l.sections_.push_back(
      {n,
       [shared, member, n](const ConfigNode& node, T* o) {
         shared->Read(node.Child(n), &(o->*member), true);
       },
       [shared, member](const T& o) { return shared->ToJson(o.*member); },
       [shared](const std::string& section) { return shared->Docs(section); }});
  ++l.num_members_;
  return l;
}

}  // namespace comand
