#include "config/field_labels.hpp"

#include <set>

#include "config/fields.hpp"

namespace octosim::config {

namespace {

// The blocks whose name a label leaves out: "mass", not "plant mass", reads right in a sweep's
// axis; the other blocks (sensors, estimator, fdi, ...) stay as context, where the same key
// means different things.
bool implied_block(const std::string& name) {
  return name == "plant" || name == "controller" || name == "disturbances" || name == "reference";
}

// Greek keys and gains as the paper writes them; the rest with spaces for underscores.
std::string human(const std::string& key) {
  static const std::pair<const char*, const char*> kGreek[] = {{"phi", "φ"},
                                                               {"theta", "θ"},
                                                               {"psi", "ψ"},
                                                               {"eta", "η"},
                                                               {"beta", "β"},
                                                               {"gamma", "γ"},
                                                               {"zeta", "ζ"},
                                                               {"wn", "ω_n"},
                                                               {"sigma", "σ"},
                                                               {"lambda", "λ"},
                                                               {"tau", "τ"},
                                                               {"mu", "μ"},
                                                               {"delta", "δ"},
                                                               {"fou_delta", "FOU δ"},
                                                               {"theta_g_bounds", "θ_g bounds"},
                                                               {"theta_f_bound", "θ_F bound"},
                                                               {"theta_f_init", "θ_F initial"},
                                                               {"theta_g_init", "θ_g initial"},
                                                               {"i_limit", "integral limit"},
                                                               {"kp", "k_p"},
                                                               {"ki", "k_i"},
                                                               {"kd", "k_d"},
                                                               {"rotor_tau", "rotor τ"},
                                                               {"omega_min", "Ω_min"},
                                                               {"omega_max", "Ω_max"},
                                                               {"omega_rate_max", "Ω̇ limit"},
                                                               {"esc_rate_hz", "ESC rate"},
                                                               {"dterm_cutoff", "D-term cutoff"},
                                                               {"boundary_scale", "boundary layer scale"}};
  for (const auto& [k, g] : kGreek)
    if (key == k) return g;
  std::string s = key;
  for (char& ch : s)
    if (ch == '_') ch = ' ';
  return s;
}

// fields.hpp writes powers as ^2 (ASCII, for the reference's plain text); people read m/s².
std::string people_unit(std::string u) {
  for (const auto& [from, to] : {std::pair{"^2", "²"}, std::pair{"^3", "³"}})
    for (std::size_t at = u.find(from); at != std::string::npos; at = u.find(from)) u.replace(at, 2, to);
  return u;
}

class LabelWriter {
 public:
  LabelWriter(std::vector<FieldLabel>& out, std::set<std::string>& seen, std::vector<std::string> path)
      : out_(out), seen_(seen), path_(std::move(path)) {}

  void number(const char* key, double&, const Range&, const char* unit, const char* doc) {
    add(key, unit, doc);
  }
  void optional_number(const char* key, std::optional<double>&, const Range&, const char* unit,
                       const char* doc) {
    add(key, unit, doc);
  }
  template <class I>
  void integer(const char* key, I&, double, double, const char* doc) {
    add(key, "", doc);
  }
  void boolean(const char* key, bool&, const char* doc) { add(key, "", doc); }
  void string(const char* key, std::string&, std::size_t, const char* doc) { add(key, "", doc); }
  template <class E>
  void enumeration(const char* key, E&, EnumNames<E>, const char* doc) {
    add(key, "", doc);
  }
  template <std::size_t N>
  void numbers(const char* key, std::array<double, N>&, const Range&, const char* unit, const char* doc) {
    // A 3-vector is x, y, z (wind, gust accelerations); the others are numbered as the paper's γ1..γ4.
    static const char* kXyz[] = {"x", "y", "z"};
    for (std::size_t i = 0; i < N; ++i)
      add(key, unit, doc, std::to_string(i), human(key) + " " + (N == 3 ? kXyz[i] : std::to_string(i + 1)));
  }
  template <class F>
  void object(const char* key, const char*, F&& fn) {
    LabelWriter w(out_, seen_, child(key));
    fn(w);
  }
  template <class T, class F>
  void list(const char* key, std::vector<T>&, const char*, F&& fn) {
    std::vector<std::string> p = child(key);
    p.push_back("*");
    LabelWriter w(out_, seen_, std::move(p));
    T sample{};
    fn(w, sample);
  }

 private:
  std::vector<std::string> child(const char* key) const {
    std::vector<std::string> p = path_;
    p.push_back(key);
    return p;
  }
  void add(const char* key, const char* unit, const char* doc, const std::string& index = "",
           const std::string& name = "") {
    FieldLabel f;
    for (const std::string& s : path_) f.pointer += "/" + s;
    f.pointer += std::string("/") + key + (index.empty() ? "" : "/" + index);
    if (!seen_.insert(f.pointer).second) return;  // a reference field shared by several types
    std::string context;
    for (std::size_t i = 0; i < path_.size(); ++i) {
      if (i == 0 && implied_block(path_[0])) continue;
      if (path_[i] == "*") continue;
      context += (context.empty() ? "" : " ") + human(path_[i]);
    }
    f.label = (name.empty() ? human(key) : name) + (context.empty() ? "" : " (" + context + ")");
    // "type" alone says nothing: the controller's type, the reference's type.
    if (path_.size() == 1 && implied_block(path_[0]) && std::string(key) == "type")
      f.label = path_[0] + " type";
    f.unit = people_unit(unit ? unit : "");
    f.meaning = doc ? doc : "";
    out_.push_back(std::move(f));
  }
  std::vector<FieldLabel>& out_;
  std::set<std::string>& seen_;
  std::vector<std::string> path_;
};

}  // namespace

const std::vector<FieldLabel>& field_labels() {
  static const std::vector<FieldLabel> table = [] {
    std::vector<FieldLabel> out;
    std::set<std::string> seen;
    RunConfig c;
    out.push_back({"/scenario", "scenario", "", "the preset that fills every field not given"});
    seen.insert("/scenario");
    LabelWriter w(out, seen, {});
    describe_run(w, c);
    // The reference's fields depend on its type: every type's, each once.
    using sim::ReferenceType;
    for (ReferenceType t : {ReferenceType::steps, ReferenceType::hover, ReferenceType::helix,
                            ReferenceType::figure8, ReferenceType::waypoints}) {
      sim::ReferenceConfig r = c.reference;
      r.type = t;
      LabelWriter rw(out, seen, {"reference"});
      describe_reference(rw, r);
    }
    return out;
  }();
  return table;
}

}  // namespace octosim::config
