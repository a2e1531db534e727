// <saflip/version.hpp>, generated at build time, names this build exactly.
#include <gtest/gtest.h>

#include <regex>
#include <string>

#include "saflip/version.hpp"

TEST(Version, NamesThisProjectVersionTargetAndBuildType) {
  EXPECT_EQ(saflip::version::kVersion, SAFLIP_EXPECTED_VERSION);
  EXPECT_EQ(saflip::version::kTarget, SAFLIP_EXPECTED_TARGET);
  const std::string build_type = SAFLIP_EXPECTED_BUILD_TYPE;
  EXPECT_EQ(saflip::version::kBuildType, build_type.empty() ? "none" : build_type);
  EXPECT_FALSE(saflip::version::kCompiler.empty());
}

TEST(Version, GitRevisionIsACommitOrSaysUnknown) {
  // `git describe --always --dirty --abbrev=12`: a bare 12-digit hash, or tag-N-g<hash>, either
  // possibly -dirty; "unknown" when built outside a git checkout.
  const std::string revision(saflip::version::kGitRevision);
  const std::regex pattern("^(unknown|([0-9a-f]{12}|.+-g[0-9a-f]{12})(-dirty)?)$");
  EXPECT_TRUE(std::regex_match(revision, pattern)) << revision;
}
