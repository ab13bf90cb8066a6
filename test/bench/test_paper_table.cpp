// The paper's Table 1 as planbench --paper prints it: its shape (the paper's columns, one row
// per map, the paper's numbers beside ours) and its main claim on our maps: improved A*'s paths
// have fewer nodes than traditional A*'s.
#include "skyplan/bench/PaperTable.h"
#include "skyplan/config/ConfigFile.h"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>
#include <vector>

using namespace skyplan;

namespace {

std::vector<std::string> cells(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string c;
  std::getline(ss, c, '|');  // before the first '|'
  while (std::getline(ss, c, '|')) {
    const auto b = c.find_first_not_of(' ');
    const auto e = c.find_last_not_of(' ');
    out.push_back(b == std::string::npos ? "" : c.substr(b, e - b + 1));
  }
  if (!out.empty() && out.back().empty()) out.pop_back();
  return out;
}

std::vector<std::string> tableLines(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream ss(text);
  std::string l;
  while (std::getline(ss, l))
    if (!l.empty() && l[0] == '|') out.push_back(l);
  return out;
}

}  // namespace

TEST(PaperTable, ShapeAndFewerNodesForImprovedAStar) {
  const std::string dir = SKYPLAN_DATA_DIR;
  const std::vector<std::string> files{dir + "/city05.cfg", dir + "/city15.cfg",
                                       dir + "/city25.cfg"};
  // Two runs per map keep the test short; the table's rule (best of N) is the same for N = 10.
  const auto rows = runPaperTable(files, 2);
  ASSERT_EQ(rows.size(), 3u);
  const std::string table = formatPaperTable(rows);
  const auto lines = tableLines(table);
  ASSERT_EQ(lines.size(), 2u + rows.size()) << table;
  const std::vector<std::string> header = cells(lines[0]);
  const std::vector<std::string> expected{"density",           "A* nodes",
                                          "A* length m",       "A* time s",
                                          "improved A* nodes", "improved A* length m",
                                          "improved A* time s"};
  EXPECT_EQ(header, expected) << table;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const auto& r = rows[i];
    ASSERT_TRUE(r.astar.solved()) << r.config << ": " << r.astar.message;
    ASSERT_TRUE(r.improved.solved()) << r.config << ": " << r.improved.message;
    EXPECT_LT(r.improved.path_nodes, r.astar.path_nodes) << r.config;
    // Any-angle paths are never longer than the cheapest grid path's length by more than the
    // flight-cost trade-off allows; here simply: not longer than the grid path.
    EXPECT_LE(r.improved.length, r.astar.length + 1e-9) << r.config;
    EXPECT_TRUE(r.astar.same_path_every_run);
    EXPECT_TRUE(r.improved.same_path_every_run);
    ASSERT_NE(r.paper, nullptr) << "densities of city05/15/25 are rows of the paper's table";
    const auto c = cells(lines[2 + i]);
    ASSERT_EQ(c.size(), 7u) << lines[2 + i];
    // Each figure cell is "ours (paper)"; the node cells parse back to the row's numbers.
    EXPECT_EQ(std::stoul(c[1]), r.astar.path_nodes);
    EXPECT_EQ(std::stoul(c[4]), r.improved.path_nodes);
    EXPECT_NE(c[1].find("(" + std::to_string(r.paper->astar_nodes) + ")"), std::string::npos);
    EXPECT_NE(c[4].find("(" + std::to_string(r.paper->improved_nodes) + ")"), std::string::npos);
  }
  EXPECT_NE(table.find("best (fastest) of 2 runs"), std::string::npos);
}

// Every number of paperTable1() against docs/method.md's Table 1, read from the file (the
// independent record of the paper's figures): a mistyped figure in the code fails here.
TEST(PaperTable, PaperNumbersAreTheOnesOfMethodMd) {
  const std::string path = std::string(SKYPLAN_DATA_DIR) + "/../docs/method.md";
  std::ifstream in(path);
  ASSERT_TRUE(in) << path;
  std::vector<std::vector<std::string>> rows;
  for (std::string l; std::getline(in, l);) {
    const auto c = cells(l);
    // The table's data rows: "| 5 % | 85 | 118.9477 | ... |" (7 cells, a percentage first).
    if (l.rfind("| ", 0) == 0 && c.size() == 7 && c[0].size() > 2 &&
        c[0].compare(c[0].size() - 2, 2, " %") == 0)
      rows.push_back(c);
  }
  const auto& t = paperTable1();
  ASSERT_EQ(rows.size(), 5u) << path;
  ASSERT_EQ(t.size(), rows.size());
  for (std::size_t i = 0; i < t.size(); ++i) {
    const auto& c = rows[i];
    const double density = std::stod(c[0]) / 100.0;
    EXPECT_NEAR(t[i].density, density, 1e-12) << c[0];
    EXPECT_EQ(t[i].astar_nodes, std::stoi(c[1])) << c[0];
    EXPECT_DOUBLE_EQ(t[i].astar_length, std::stod(c[2])) << c[0];
    EXPECT_DOUBLE_EQ(t[i].astar_time, std::stod(c[3])) << c[0];
    EXPECT_EQ(t[i].improved_nodes, std::stoi(c[4])) << c[0];
    EXPECT_DOUBLE_EQ(t[i].improved_length, std::stod(c[5])) << c[0];
    EXPECT_DOUBLE_EQ(t[i].improved_time, std::stod(c[6])) << c[0];
    EXPECT_EQ(paperRowFor(density), &t[i]) << c[0];
    EXPECT_EQ(paperRowFor(density + 0.01), nullptr) << c[0];  // between (or above) the rows
  }
  EXPECT_EQ(paperRowFor(0.0), nullptr);
}

TEST(PaperTable, BadInput) {
  EXPECT_THROW(runPaperTable({std::string(SKYPLAN_DATA_DIR) + "/no-such.cfg"}, 1), ConfigError);
  EXPECT_THROW(runPaperTable({std::string(SKYPLAN_DATA_DIR) + "/city05.cfg"}, 0),
               std::invalid_argument);
}
