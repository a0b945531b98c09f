// The shared libraries export the public ABI only (docs/architecture.md, "Exports"): every name
// libpushgn.so and libpushgn_planner.so export, as `nm -D --defined-only` lists them, is a C
// function their public C header declares, a C++ name of namespace pushgn outside its private
// namespaces, or a standard-library template instantiation (vague linkage, which libstdc++'s own
// declarations make default), and the one bridge the planner's C API shares with the runtime's.
// A static build checks shared copies linked from the static libraries' objects.
#include <gtest/gtest.h>

#include <cctype>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace {

struct Symbol {
  char type = '?';  // nm's letter: T code, W weak, V weak object, u unique global, ...
  std::string name;
};

// `nm -D` of a shared library (`--defined-only` or `--undefined-only`).
std::vector<Symbol> dynamic_symbols(const std::string& library, const char* which) {
  const std::string command = std::string("nm -D ") + which + " '" + library + "' 2>&1";
  FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr) return {};
  std::string out;
  char buffer[4096];
  while (std::fgets(buffer, sizeof buffer, pipe) != nullptr) out += buffer;
  EXPECT_EQ(pclose(pipe), 0) << command << ":\n" << out;
  std::vector<Symbol> symbols;
  std::istringstream lines(out);
  std::string line;
  while (std::getline(lines, line)) {
    // "ADDRESS TYPE NAME" (defined) or "TYPE NAME" (undefined).
    std::istringstream fields(line);
    std::vector<std::string> f;
    for (std::string w; fields >> w;) f.push_back(w);
    if (f.size() < 2 || f[f.size() - 2].size() != 1) continue;
    symbols.push_back({f[f.size() - 2][0], f.back()});
  }
  return symbols;
}

// The C functions a C header declares ("pushgn_xxx(").
std::set<std::string> declared_c_functions(const std::string& header) {
  std::ifstream in(header);
  EXPECT_TRUE(in) << header;
  std::stringstream text;
  text << in.rdbuf();
  const std::string s = text.str();
  const auto word = [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; };
  std::set<std::string> names;
  for (std::size_t at = s.find("pushgn_"); at != std::string::npos; at = s.find("pushgn_", at + 1)) {
    if (at > 0 && word(s[at - 1])) continue;
    std::size_t end = at;
    while (end < s.size() && word(s[end])) ++end;
    std::size_t next = end;
    while (next < s.size() && std::isspace(static_cast<unsigned char>(s[next]))) ++next;
    if (next < s.size() && s[next] == '(') names.insert(s.substr(at, end - at));
  }
  return names;
}

// Where a mangled C++ name belongs: the first component of its (outermost) entity, after the
// special-name prefixes (vtable, typeinfo, guard variable, thunks, local entities).
enum class Home { pushgn_public, pushgn_private, pushgn_bridge, standard, other };

Home home_of(const std::string& mangled) {
  std::size_t i = 2;  // after "_Z"
  const auto starts = [&](const char* p) { return mangled.compare(i, std::char_traits<char>::length(p), p) == 0; };
  for (bool more = true; more;) {
    more = false;
    for (const char* p : {"TV", "TI", "TS", "TT", "GV", "GR", "TH", "TW", "Z"}) {
      if (starts(p)) {
        i += std::char_traits<char>::length(p);
        more = true;
      }
    }
    if (starts("Th") || starts("Tv") || starts("Tc")) {  // thunks: offsets up to '_' (Tv: two of them)
      const int offsets = starts("Th") ? 1 : 2;
      i += 2;
      for (int k = 0; k < offsets; ++k) i = mangled.find('_', i) + 1;
      more = true;
    }
  }
  if (starts("N")) {
    ++i;
    while (i < mangled.size() &&
           (mangled[i] == 'K' || mangled[i] == 'V' || mangled[i] == 'r' || mangled[i] == 'R' || mangled[i] == 'O'))
      ++i;
  }
  if (i + 1 < mangled.size() && mangled[i] == 'S' && std::string("tabsiod").find(mangled[i + 1]) != std::string::npos)
    return Home::standard;
  if (!starts("6pushgn")) return Home::other;
  i += 7;
  for (const char* p : {"6detail", "4pgnw", "7kernels"}) {
    if (starts(p)) return Home::pushgn_private;
  }
  if (starts("6bridge")) return Home::pushgn_bridge;
  return Home::pushgn_public;
}

// The names that must not be exported, with the reason, for a library whose public C header
// declares `c_api`.
std::vector<std::string> violations(const std::vector<Symbol>& symbols, const std::set<std::string>& c_api,
                                    bool bridge_allowed) {
  std::vector<std::string> bad;
  for (const Symbol& s : symbols) {
    // AddressSanitizer's one-definition indicator of an exported global is judged as the global.
    const std::string odr = "__odr_asan.";
    const std::string name = s.name.rfind(odr, 0) == 0 ? s.name.substr(odr.size()) : s.name;
    if (name.rfind("_Z", 0) != 0) {
      if (!c_api.count(name)) bad.push_back(s.name + " (a C name its public header does not declare)");
      continue;
    }
    const bool vague = s.type == 'W' || s.type == 'V' || s.type == 'u';
    switch (home_of(name)) {
      case Home::pushgn_public:
        break;
      case Home::pushgn_private:
        bad.push_back(s.name + " (pushgn's private namespaces)");
        break;
      case Home::pushgn_bridge:
        if (!bridge_allowed) bad.push_back(s.name + " (the bridge is the runtime's)");
        break;
      case Home::standard:
        if (!vague) bad.push_back(s.name + " (a standard-library name defined here)");
        break;
      case Home::other:
        bad.push_back(s.name + " (neither pushgn's nor the standard library's)");
        break;
    }
  }
  return bad;
}

bool has_prefix(const std::vector<Symbol>& symbols, const std::string& prefix) {
  for (const Symbol& s : symbols) {
    if (s.name.rfind(prefix, 0) == 0) return true;
  }
  return false;
}

std::string joined(const std::vector<std::string>& v) {
  std::string out;
  for (const std::string& s : v) out += "  " + s + "\n";
  return out;
}

const std::string kHeaders = PUSHGN_PUBLIC_HEADERS;

TEST(Exports, ClassifierKnowsTheNamespaces) {
  EXPECT_EQ(home_of("_ZN6pushgn6detail11read_objectERKN8nlohmann"), Home::pushgn_private);
  EXPECT_EQ(home_of("_ZNK6pushgn6detail11JsonLocator5whereERKNSt7__cxx1112basic_string"), Home::pushgn_private);
  EXPECT_EQ(home_of("_ZZN6pushgn6detail12c_last_errorB5cxx11EvE7message"), Home::pushgn_private);
  EXPECT_EQ(home_of("_ZGVZN6pushgn6detail12c_last_errorB5cxx11EvE7message"), Home::pushgn_private);
  EXPECT_EQ(home_of("_ZTVN6pushgn6detail1DE"), Home::pushgn_private);
  EXPECT_EQ(home_of("_ZN6pushgn4pgnw5parseEv"), Home::pushgn_private);
  EXPECT_EQ(home_of("_ZN6pushgn6bridge12c_last_errorB5cxx11Ev"), Home::pushgn_bridge);
  EXPECT_EQ(home_of("_ZN6pushgn5Model4loadERKNSt7__cxx1112basic_stringIcSt11char_traitsIcESaIcEEE"),
            Home::pushgn_public);
  EXPECT_EQ(home_of("_ZNK6pushgn9Predictor7optionsEv"), Home::pushgn_public);
  EXPECT_EQ(home_of("_ZTIN6pushgn5ErrorE"), Home::pushgn_public);
  EXPECT_EQ(home_of("_ZThn8_N6pushgn1XD1Ev"), Home::pushgn_public);
  EXPECT_EQ(home_of("_ZNSt6vectorIN6pushgn6ObjectESaIS1_EED2Ev"), Home::standard);
  EXPECT_EQ(home_of("_ZTISt13_Mutex_baseILN9__gnu_cxx12_Lock_policyE2EE"), Home::standard);
  EXPECT_EQ(home_of("_ZNSaIcED2Ev"), Home::standard);
  EXPECT_EQ(home_of("_ZN5Eigen8internal15queryCacheSizesERiS1_S1_"), Home::other);
  EXPECT_EQ(home_of("_ZN8nlohmann16json_abi_v3_11_210basic_json"), Home::other);
}

TEST(Exports, TheRuntimeExportsItsPublicAbiOnly) {
  const std::vector<Symbol> symbols = dynamic_symbols(PUSHGN_RUNTIME_LIBRARY, "--defined-only");
  ASSERT_FALSE(symbols.empty()) << PUSHGN_RUNTIME_LIBRARY;
  const std::vector<std::string> bad =
      violations(symbols, declared_c_functions(kHeaders + "/pushgn.h"), /*bridge_allowed=*/true);
  EXPECT_TRUE(bad.empty()) << PUSHGN_RUNTIME_LIBRARY << " exports " << bad.size() << " names outside its public ABI:\n"
                           << joined(bad);
  // What integrators link against is there: the C API, the C++ API, Error's typeinfo (to catch it).
  EXPECT_TRUE(has_prefix(symbols, "pushgn_last_error"));
  EXPECT_TRUE(has_prefix(symbols, "pushgn_predict"));
  EXPECT_TRUE(has_prefix(symbols, "_ZN6pushgn5Model4load"));
  EXPECT_TRUE(has_prefix(symbols, "_ZN6pushgn9Predictor7predict"));
  EXPECT_TRUE(has_prefix(symbols, "_ZTIN6pushgn5ErrorE"));
  // The one name outside the public headers: the C API's error string, for the planner's C API.
  EXPECT_TRUE(has_prefix(symbols, "_ZN6pushgn6bridge12c_last_error"));
  std::cout << PUSHGN_RUNTIME_LIBRARY << ": " << symbols.size() << " exported names\n";
}

TEST(Exports, ThePlannerExportsItsPublicAbiOnly) {
  const std::vector<Symbol> symbols = dynamic_symbols(PUSHGN_PLANNER_LIBRARY, "--defined-only");
  ASSERT_FALSE(symbols.empty()) << PUSHGN_PLANNER_LIBRARY;
  const std::vector<std::string> bad =
      violations(symbols, declared_c_functions(kHeaders + "/pushgn_planner.h"), /*bridge_allowed=*/false);
  EXPECT_TRUE(bad.empty()) << PUSHGN_PLANNER_LIBRARY << " exports " << bad.size() << " names outside its public ABI:\n"
                           << joined(bad);
  EXPECT_TRUE(has_prefix(symbols, "pushgn_plan_goal"));
  EXPECT_TRUE(has_prefix(symbols, "_ZN6pushgn7Planner4plan"));
  EXPECT_TRUE(has_prefix(symbols, "_ZN6pushgn17ObservationFilter7observe"));
  EXPECT_TRUE(has_prefix(symbols, "_ZTIN6pushgn16PushOutcomeModelE"));
  std::cout << PUSHGN_PLANNER_LIBRARY << ": " << symbols.size() << " exported names\n";
}

// The planner uses the runtime's public ABI only, and writes the C API's one error string through
// the bridge (so pushgn_last_error() reports planner errors too).
TEST(Exports, ThePlannerNeedsOnlyTheRuntimesPublicAbi) {
  const std::vector<Symbol> needed = dynamic_symbols(PUSHGN_PLANNER_LIBRARY, "--undefined-only");
  std::vector<std::string> bad;
  bool bridge = false;
  for (const Symbol& s : needed) {
    if (s.name.rfind("_Z", 0) != 0) continue;
    const Home h = home_of(s.name);
    if (h == Home::pushgn_private) bad.push_back(s.name);
    bridge = bridge || h == Home::pushgn_bridge;
  }
  EXPECT_TRUE(bad.empty()) << PUSHGN_PLANNER_LIBRARY << " needs private runtime names:\n" << joined(bad);
  EXPECT_TRUE(bridge) << "the planner's C API must write the runtime's error string";
}

}  // namespace
