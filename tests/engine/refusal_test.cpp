// Refusal, the one exception of a user's mistake: every Error it carries, the first as what(),
// and a type of its own, apart from the std::runtime_error of failures that are not the user's.

#include <gtest/gtest.h>

#include <stdexcept>
#include <type_traits>

#include "engine/core/error.hpp"

namespace hstsim {
namespace {

TEST(RefusalException, CarriesEveryErrorTheFirstAsWhat) {
  const Refusal r({{ErrorKind::invalid, "dt", "must be > 0"}, {ErrorKind::not_found, "run", "no compared run \"x\""}});
  ASSERT_EQ(r.errors().size(), 2u);
  EXPECT_EQ(r.path(), "dt");
  EXPECT_EQ(r.error(), (Error{ErrorKind::invalid, "dt", "must be > 0"}));
  EXPECT_STREQ(r.what(), "must be > 0");
  EXPECT_EQ(to_string(r.error()), "dt: must be > 0");
  EXPECT_EQ(r.errors()[1].kind, ErrorKind::not_found);
}

TEST(RefusalException, OnePathAndMessageIsOneInvalidError) {
  const Refusal r("--out", "no file name");
  EXPECT_EQ(r.errors(), (std::vector<Error>{{ErrorKind::invalid, "--out", "no file name"}}));
}

TEST(RefusalException, AnEmptyListIsTheWholeInputRefused) {
  const Refusal r(std::vector<Error>{});
  EXPECT_EQ(r.errors(), (std::vector<Error>{{ErrorKind::invalid, "", "refused"}}));
}

TEST(RefusalException, IsNoRuntimeErrorAndCopiesWithoutThrowing) {
  static_assert(std::is_base_of_v<std::exception, Refusal>);
  static_assert(!std::is_base_of_v<std::runtime_error, Refusal>, "a catch of runtime_error is for failures, not refusals");
  static_assert(std::is_nothrow_copy_constructible_v<Refusal>);
  const Refusal a("x", "y");
  const Refusal b = a;
  EXPECT_EQ(&a.errors(), &b.errors()) << "a copy shares the errors";
}

}  // namespace
}  // namespace hstsim
