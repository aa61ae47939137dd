// The JSON writer and reader of summary.json and critical.json.
#include <gtest/gtest.h>

#include <cmath>

#include "src/io/json.hpp"

using ignis::io::Json;

TEST(Json, RoundTripsNestedValues) {
  Json j(Json::Object{});
  j.set("drift.energy", 3.5e-14, true);
  j.set("drift.mass", 0.0, true);
  j.set("exit", "ok \"quoted\"\n");
  j.set("f_d", nullptr);
  j.set("detonated", true);
  j.set("positions", std::vector<double>{0.02, 0.3});
  const Json back = Json::parse(j.dump(), "test");
  EXPECT_EQ(back.at("drift.energy").number(), 3.5e-14);  // numbers round-trip exactly
  EXPECT_EQ(back.at("drift.mass").number(), 0.0);
  EXPECT_EQ(back.at("exit").string(), "ok \"quoted\"\n");
  EXPECT_TRUE(back.at("f_d").is_null());
  EXPECT_TRUE(back.at("detonated").boolean());
  EXPECT_TRUE(back.at("no.such.key").is_null());
}

TEST(Json, NonFiniteNumbersAreWrittenAsNull) {
  Json j(Json::Object{});
  j.set("x", std::nan(""));
  EXPECT_TRUE(Json::parse(j.dump()).at("x").is_null());
}

TEST(Json, MalformedInputNamesTheOffset) {
  try {
    Json::parse("{\"a\": 1,, }", "summary.json");
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("summary.json: offset"), std::string::npos) << e.what();
  }
  EXPECT_THROW(Json::parse("[1, 2"), std::runtime_error);
  EXPECT_THROW(Json::parse("{} x"), std::runtime_error);
}
