// test_param_table.cpp — the parameter-table mechanism on the DCH table: names, ranges that hold
// both presets, stated units (degrees in, radians stored, exactly as the handlers converted
// before), text as flags take it, and floats stated as written.
#include <gtest/gtest.h>

#include <set>

#include "core/features/dch_fields.h"
#include "core/geometry/angles.h"

namespace graspd {
namespace {

TEST(DchFields, NamesAreUniqueAndEveryPresetLiesInTheRanges) {
  std::set<std::string> names;
  for (const DchField& f : dch_fields()) {
    EXPECT_TRUE(names.insert(f.name).second) << f.name;
    EXPECT_EQ(f.name.find_first_not_of("abcdefghijklmnopqrstuvwxyz0123456789_"),
              std::string::npos)
        << f.name;
    EXPECT_EQ(find_field(dch_fields(), f.name), &f);
    for (const std::string& preset : dch_preset_names())
      for (int c = 0; c < f.components; ++c)
        EXPECT_NO_THROW(check_stated(f, get_value(dch_preset(preset), f, c)))
            << preset << " " << f.name;
  }
  EXPECT_EQ(find_field(dch_fields(), "radius"), nullptr);  // units are in the names
}

TEST(DchFields, StatedUnitsConvertAsTheHandlersDid) {
  DchParams p;
  const DchField& width = *find_field(dch_fields(), "bin_width_deg");
  set_value(p, width, 15.0);
  EXPECT_EQ(p.bin_width_rad, 15.0 * kRadiansPerDegree);  // bit for bit
  EXPECT_DOUBLE_EQ(get_value(p, width), 15.0);
  EXPECT_THROW(set_value(p, width, 0.0), std::invalid_argument);
  const DchField& axis = *find_field(dch_fields(), "axis");
  ASSERT_EQ(axis.components, 3);
  set_value(p, axis, 1.0, 2);
  EXPECT_EQ(p.frame.global_axis.z(), 1.0f);
  const DchField& count = *find_field(dch_fields(), "band_count");
  EXPECT_THROW(set_value(p, count, 2.5), std::invalid_argument);
  try {
    set_value(p, count, 0.0);
    ADD_FAILURE() << "0 bands accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "band_count must be in 1…360");
  }
  // A float is stated as the decimal it was written as, and reads back to the same bits.
  const DchField& anisotropy = *find_field(dch_fields(), "lrf_min_anisotropy");
  EXPECT_EQ(get_value(p, anisotropy), 0.001);
  set_value(p, anisotropy, get_value(p, anisotropy));
  EXPECT_EQ(p.frame.lrf_min_anisotropy, 1e-3f);
}

TEST(DchFields, TextAsFlagsTakeIt) {
  const DchField& shape = *find_field(dch_fields(), "band_shape");
  EXPECT_EQ(parse_stated(shape, "full_line", "--band-shape"), 1.0);
  EXPECT_EQ(parse_stated(shape, "full", "--band-shape"), 1.0);  // an unambiguous beginning
  EXPECT_THROW(parse_stated(shape, "diagonal", "--band-shape"), std::invalid_argument);
  ParamInfo twins = shape;
  twins.choices = {"half_line", "half_plane"};
  EXPECT_THROW(parse_stated(twins, "half", "--x"), std::invalid_argument);  // ambiguous
  const DchField& normalize = *find_field(dch_fields(), "normalize_bands");
  EXPECT_EQ(parse_stated(normalize, "false", "--normalize-bands"), 0.0);
  EXPECT_THROW(parse_stated(normalize, "maybe", "--normalize-bands"), std::invalid_argument);
  EXPECT_THROW(parse_stated(*find_field(dch_fields(), "radius_m"), "3cm", "--radius-m"),
               std::invalid_argument);
  EXPECT_EQ(flag_name(normalize), "--normalize-bands");
  EXPECT_EQ(value_text(shape, 1.0), "full_line");
}

}  // namespace
}  // namespace graspd
