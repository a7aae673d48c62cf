#include "lvbrt/base/diagnostics.h"

#include <gtest/gtest.h>

#include <sstream>

namespace lvbrt {
namespace {

TEST(Diagnostics, EachKindPrintsOnceWithItsCountAndFirstLocation) {
  Diagnostics d;
  d.warn("zero-normal", FileLoc{"a.aff", 3}, "zero normals");
  d.warn("zero-normal", FileLoc{"b.aff", 9}, "other text");
  d.warn("k-redefined", FileLoc{"c.aff", 1}, "defined again");
  d.warn("no-location", FileLoc{}, "plain");
  EXPECT_EQ(d.count("zero-normal"), 2u);
  EXPECT_EQ(d.count("missing"), 0u);
  std::ostringstream out;
  d.print(out);
  EXPECT_EQ(out.str(),
            "a.aff:3: warning: zero normals (2 times)\n"
            "c.aff:1: warning: defined again\n"
            "warning: plain\n");
}

TEST(InputError, WhatCombinesLocationAndMessage) {
  const InputError located(FileLoc{"x.ply", 12}, "bad number");
  EXPECT_STREQ(located.what(), "x.ply:12: bad number");
  EXPECT_EQ(located.message(), "bad number");
  EXPECT_EQ(located.loc().line, 12);
  EXPECT_STREQ(InputError(FileLoc{"x.ply", 0}, "empty").what(), "x.ply: empty");
  EXPECT_STREQ(InputError("plain").what(), "plain");
}

}  // namespace
}  // namespace lvbrt
