// The parameter table's built-in defaults load as their kinds, within their bounds.
#include <gtest/gtest.h>

#include <set>
#include <variant>

#include "core/parameters.hpp"
#include "io/config.hpp"

using namespace crumble;

namespace {

// The value has the C++ type that the kind's getter reads.
bool holds_kind(const ParamSpec& s, const ParamValue& v) {
  switch (s.kind) {
    case ParamKind::Real: return std::holds_alternative<double>(v);
    case ParamKind::RealOrAuto:
      return std::holds_alternative<double>(v) ||
             (std::holds_alternative<std::string>(v) && std::get<std::string>(v) == "auto");
    case ParamKind::Integer: return std::holds_alternative<std::int64_t>(v);
    case ParamKind::Bool: return std::holds_alternative<bool>(v);
    case ParamKind::Text:
    case ParamKind::Choice: return std::holds_alternative<std::string>(v);
    default: return true;  // ranges: read by range(), which checks the pair itself
  }
}

}  // namespace

TEST(Config, EveryBuiltInDefaultLoadsAsItsKind) {
  // One stage of each type, so that every stage key gets its default too.
  std::set<std::string> types;
  for (const auto& s : parameter_table())
    if (s.key.rfind("stage.", 0) == 0) types.insert(s.key.substr(6, s.key.find('.', 6) - 6));
  std::string toml;
  for (const auto& t : types) {
    toml += "[[stage]]\ntype = \"" + t + "\"\n";
    for (const auto& s : parameter_table())  // the keys a stage must be given: any valid value
      if (s.def.empty() && s.key.rfind("stage." + t + ".", 0) == 0)
        toml += s.key.substr(7 + t.size()) + " = " + (s.kind == ParamKind::Integer ? "1" : "1.0") + "\n";
  }
  const ParamSet ps = parse_config(toml, "defaults.toml", ".");
  std::size_t checked = 0;
  for (const auto& s : parameter_table()) {
    if (s.def.empty()) continue;  // required: no default
    if (s.key.rfind("stage.", 0) == 0) {
      const auto type = s.key.substr(6, s.key.find('.', 6) - 6);
      const auto name = s.key.substr(s.key.find('.', 6) + 1);
      for (const auto& st : ps.stages)
        if (st.type == type) {
          ASSERT_TRUE(st.values.count(name)) << s.key;
          EXPECT_TRUE(holds_kind(s, st.values.at(name))) << s.key << " = " << s.def;
          ++checked;
        }
    } else {
      ASSERT_TRUE(ps.values.count(s.key)) << s.key;
      EXPECT_TRUE(holds_kind(s, ps.values.at(s.key))) << s.key << " = " << s.def;
      ++checked;
    }
  }
  EXPECT_GT(checked, 60u);
  // The case that slipped through once: a real parameter whose default is an integer literal.
  EXPECT_DOUBLE_EQ(ps.real("analysis.box_min_occupancy"), 8.0);
}

TEST(Config, ACaseWithoutStagesRunsThePapersThree) {
  const ParamSet ps = parse_config("[sample]\nnx = 12\nny = 12\n", "nostage.toml", ".");
  const ParamSet paper = load_config(std::string(CRUMBLE_SOURCE_DIR) + "/examples/paper.toml");
  ASSERT_EQ(ps.stages.size(), 3u);
  EXPECT_EQ(ps.stages[0].type, "compress");
  EXPECT_EQ(ps.stages[1].type, "relax");
  EXPECT_EQ(ps.stages[2].type, "fracture");
  for (std::size_t k = 0; k < 3; ++k) EXPECT_EQ(ps.stages[k].values, paper.stages[k].values) << ps.stages[k].type;
  EXPECT_DOUBLE_EQ(std::get<double>(ps.stages[0].values.at("pressure")), 25.0);
  EXPECT_DOUBLE_EQ(std::get<double>(ps.stages[1].values.at("gamma0")), 2.35e-2);
  EXPECT_DOUBLE_EQ(std::get<double>(ps.stages[2].values.at("pressure")), 10.0);
  // Given stages are kept as they are: no defaults added to them.
  const ParamSet one = parse_config("[[stage]]\ntype = \"fracture\"\n", "one.toml", ".");
  ASSERT_EQ(one.stages.size(), 1u);
  EXPECT_EQ(one.stages[0].type, "fracture");
}

TEST(Config, AnOutOfRangeValueEndsAtItsRangeOrUnit) {
  auto message = [](const std::string& toml) {
    try {
      parse_config(toml, "case.toml", ".");
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(message("[sample]\nnx = -3\n"), "case.toml:2: 'sample.nx' = -3 is out of range [0, 1000000]");
  EXPECT_EQ(message("[contact]\nchi = 80.0\n"), "case.toml:2: 'contact.chi' = 80 is out of range [0, 50] %");
  EXPECT_EQ(message("[[stage]]\ntype = \"relax\"\ngamma0 = 0.0\n"),
            "case.toml:3: 'stage.relax.gamma0' = 0 is out of range (0, 10]");
  ParamSet ps = parse_config("", "case.toml", ".");
  try {
    apply_override(ps, "sample.nx=-3");
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_STREQ(e.what(), "--set sample.nx: 'sample.nx' = -3 is out of range [0, 1000000]");
  }
}
