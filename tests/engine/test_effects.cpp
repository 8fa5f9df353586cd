// The effects framework: every registered effect has its two case keys, is off by default and round-trips
// through the resolved case; each effect acts where it says (here: rolling resistance on the contact law).
#include <gtest/gtest.h>

#include "engine/case.hpp"
#include "engine/effect.hpp"
#include "engine/errors.hpp"
#include "engine/simulation.hpp"

using namespace cohesim;

TEST(Effects, EveryEffectHasItsKeysOffByDefault) {
  ASSERT_FALSE(effect_registry().empty());
  const auto table = case_key_table();
  for (const auto& e : effect_registry()) {
    const auto find = [&](const std::string& key) {
      for (const auto& k : table)
        if (k.key == key) return k;
      ADD_FAILURE() << "no key " << key;
      return CaseKeyInfo{};
    };
    EXPECT_EQ(find("effects." + e.name + ".enabled").default_value, "false") << e.name;
    EXPECT_DOUBLE_EQ(std::stod(find("effects." + e.name + ".strength").default_value), e.default_strength) << e.name;
    EXPECT_EQ(find_effect(e.name), &e);
    EXPECT_EQ(Case{}.effect(e.name), nullptr);  // off: no strength to act with
  }
  EXPECT_EQ(find_effect("no_such_effect"), nullptr);
}

TEST(Effects, EveryRealisticRangeIsAStrengthThePapersCaseAccepts) {
  // The range a withheld-effect benchmark draws from: a model error has none; every other effect has a range
  // of some width, one-sided ones on the positive side, within the physical top, and both of its ends pass the
  // effect's own check on the paper's case.
  const Case paper = load_case(std::string(COHESIM_SOURCE_DIR) + "/assets/cases/paper-85C.toml");
  for (const auto& e : effect_registry()) {
    if (e.named_only) {
      EXPECT_EQ(e.realistic_low, 0.0) << e.name;
      EXPECT_EQ(e.realistic_high, 0.0) << e.name;
      continue;
    }
    EXPECT_LT(e.realistic_low, e.realistic_high) << e.name;
    if (!e.two_sided) EXPECT_GE(e.realistic_low, 0.0) << e.name;
    if (e.max_strength > 0) EXPECT_LE(e.realistic_high, e.max_strength) << e.name;
    for (double s : {e.realistic_low, e.realistic_high}) {
      EffectSetting setting{true, s, {}};
      for (const auto& o : e.options) setting.options.emplace_back(o.name, o.default_value);
      if (e.check) EXPECT_NO_THROW(e.check(setting, paper)) << e.name << " at " << s;
    }
  }
}

TEST(Effects, SwitchedOnFromACaseFileAndEchoed) {
  const Case c = case_from_toml_text(
      "[effects]\nrolling_resistance.enabled = true\nrolling_resistance.strength = 0.08\n", "e.toml");
  ASSERT_NE(c.effect("rolling_resistance"), nullptr);
  EXPECT_DOUBLE_EQ(*c.effect("rolling_resistance"), 0.08);
  const Case again = case_from_toml_text(case_to_toml(c), "again.toml");
  ASSERT_NE(again.effect("rolling_resistance"), nullptr);
  EXPECT_DOUBLE_EQ(*again.effect("rolling_resistance"), 0.08);
  EXPECT_TRUE(differing_keys(c, again).empty());
  // The strength alone does not switch it on.
  const Case off = case_from_toml_text("[effects]\nrolling_resistance.strength = 0.08\n", "off.toml");
  EXPECT_EQ(off.effect("rolling_resistance"), nullptr);
  EXPECT_THROW(case_from_toml_text("[effects]\nrolling_resistence.enabled = true\n", "typo.toml"), InputError);
}

TEST(Effects, RollingResistanceSetsTheContactsRollingFriction) {
  Case c;
  c.contact.rolling_friction = 0.0;
  EXPECT_DOUBLE_EQ(dem_settings_from_case(c).contact.rolling_friction, 0.0);
  apply_overrides(c, {{"effects.rolling_resistance.enabled", "true"}, {"effects.rolling_resistance.strength", "0.07"}});
  EXPECT_DOUBLE_EQ(dem_settings_from_case(c).contact.rolling_friction, 0.07);
  EXPECT_TRUE(dem_settings_from_case(c).contact.rolling());
  c.contact.rolling_friction = 0.02;  // the effect, when on, replaces the contact key
  EXPECT_DOUBLE_EQ(dem_settings_from_case(c).contact.rolling_friction, 0.07);
}
