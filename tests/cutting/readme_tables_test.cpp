// cutting/README.md carries the state tables printed by `cutting_tables`; this keeps them equal.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "state_tables_markdown.h"
#include "test_data.h"

namespace softcut::cutting {
namespace {

TEST(CuttingReadme, TablesEqualTheToolOutput) {
  const auto path = softcut::testing::source_dir() / "cutting" / "README.md";
  std::ifstream in(path);
  ASSERT_TRUE(in) << "cannot read " << path;
  std::stringstream document;
  document << in.rdbuf();
  EXPECT_EQ(with_tables_replaced(document.str(), cut_state_machine()), document.str())
      << "cutting/README.md is stale: run `cutting_tables --update cutting/README.md`";
}

TEST(CuttingReadme, MissingMarkersAreReported) {
  EXPECT_THROW(with_tables_replaced("no markers here", cut_state_machine()), std::invalid_argument);
}

}  // namespace
}  // namespace softcut::cutting
