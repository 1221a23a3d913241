// The canonical form of a table set's content (src/formats/table_hash_form.h):
// the exact text, byte for byte, for a small set, and TableSet::content_sha256
// is the SHA-256 of it (calforge-rt checks files against the same form:
// tests/integration/test_calforge_rt.cpp).
#include "table_hash_form.h"

#include <gtest/gtest.h>

#include <string>

#include "core/sha256.hpp"
#include "core/table_set.hpp"

namespace {

void append(void* ctx, const char* bytes, std::size_t n) { static_cast<std::string*>(ctx)->append(bytes, n); }

TEST(TableHashForm, IsTheDocumentedTextByteForByte) {
  const double bp[] = {0.0, 0.1, 1e300};
  const double v[] = {-2.5, 1.0 / 3.0, 0.0};
  const cf_hash_axis ax = {"soc_pct", "%", "state of charge", bp, 3};
  const cf_hash_attribute at[] = {{"ecu", "yes"}, {"note", "a:b\nc"}};
  const cf_hash_table t = {"tau", "N*m", "", &ax, 1, v, 3, at, 2};
  std::string s;
  cf_hash_form_set(append, &s, "demo", "two words", 1);
  cf_hash_form_table(append, &s, &t);
  EXPECT_EQ(s,
            "calforge table set content v1\n"
            "set 4:demo\n"
            "description 9:two words\n"
            "tables 1\n"
            "table 3:tau\n"
            "unit 3:N*m\n"
            "description 0:\n"
            "axes 1\n"
            "axis 7:soc_pct\n"
            "unit 1:%\n"
            "description 15:state of charge\n"
            "breakpoints 3 0 0.10000000000000001 1.0000000000000001e+300\n"
            "values 3 -2.5 0.33333333333333331 0\n"
            "attributes 2\n"
            "key 3:ecu\n"
            "value 3:yes\n"
            "key 4:note\n"
            "value 5:a:b\nc\n");
}

TEST(TableHashForm, IsWhatTableSetHashes) {
  cf::TableSet set;
  set.name = "demo";
  set.description = "two words";
  cf::TableAxis soc{"soc_pct", "%", "state of charge", {0.0, 0.1, 1e300}};
  cf::Table t{"tau", "N*m", "", {soc}, {-2.5, 1.0 / 3.0, 0.0}, {{"note", "a:b\nc"}, {"ecu", "yes"}}};
  set.tables = {t};
  const double bp[] = {0.0, 0.1, 1e300};
  const double v[] = {-2.5, 1.0 / 3.0, 0.0};
  const cf_hash_axis ax = {"soc_pct", "%", "state of charge", bp, 3};
  const cf_hash_attribute at[] = {{"ecu", "yes"}, {"note", "a:b\nc"}};  // key order
  const cf_hash_table view = {"tau", "N*m", "", &ax, 1, v, 3, at, 2};
  std::string s;
  cf_hash_form_set(append, &s, "demo", "two words", 1);
  cf_hash_form_table(append, &s, &view);
  EXPECT_EQ(set.content_sha256(), cf::sha256_hex(s));
}

}  // namespace
