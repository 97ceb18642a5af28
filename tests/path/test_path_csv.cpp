// The path CSV format (docs/path.md): round trip, header, comments, whitespace, every
// validation error with its line number, and a 100k-row file.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "ppfc/problems/path.hpp"
#include "scratch_dir.hpp"

namespace {

using Eigen::Vector3d;
using ppfc::problems::format_path_csv;
using ppfc::problems::load_path_csv;
using ppfc::problems::parse_path_csv;
using ppfc::problems::Path;
using ppfc::problems::PathError;
using ppfc::problems::write_path_csv;

std::filesystem::path temp_file(const std::string& name) {
  std::random_device rd;
  return ::ppfc::testing::scratch_dir() / ("ppfc_test_path_" + std::to_string(rd()) + "_" + name);
}

// Expects parse_path_csv(text, "t.csv") to throw a PathError whose message contains
// every needle.
void expect_error(const std::string& text, const std::vector<std::string>& needles) {
  try {
    (void)parse_path_csv(text, "t.csv");
    ADD_FAILURE() << "no PathError for:\n" << text;
  } catch (const PathError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("t.csv"), std::string::npos) << msg;
    for (const auto& needle : needles) {
      EXPECT_NE(msg.find(needle), std::string::npos) << "'" << needle << "' not in: " << msg;
    }
  }
}

TEST(PathCsv, ParsesWithHeaderCommentsBlankLinesAndWhitespace) {
  const std::string text =
      "# a path\n"
      "\n"
      "  x , y , z , nx , ny , nz  \r\n"
      "0, 0, 0, 0, 0, 2   # first point, axis not unit\r\n"
      "\t1e-2 ,0,0,0,0,1\n"
      "   \n"
      "# trailing comment\n"
      "+0.03,-0,0,0,1e-3,1";  // no final newline
  const Path path = parse_path_csv(text, "mem");
  ASSERT_EQ(path.num_points(), 3u);
  EXPECT_EQ(path.point(1), Vector3d(0.01, 0, 0));
  EXPECT_EQ(path.axis(0), Vector3d(0, 0, 1));
  EXPECT_NEAR(path.axis(2).norm(), 1.0, 1e-15);
  EXPECT_DOUBLE_EQ(path.length(), 0.03);
}

TEST(PathCsv, HeaderIsOptional) {
  const std::string rows = "0,0,0,0,0,1\n1,0,0,0,0,1\n";
  const Path a = parse_path_csv(rows);
  const Path b = parse_path_csv("x,y,z,nx,ny,nz\n" + rows);
  EXPECT_EQ(a.num_points(), 2u);
  EXPECT_EQ(b.num_points(), 2u);
  EXPECT_EQ(a.points(), b.points());
}

TEST(PathCsv, RoundTripIsExact) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<Vector3d> pts, axes;
  Vector3d p = Vector3d::Zero();
  for (int i = 0; i < 200; ++i) {
    pts.push_back(p);
    axes.push_back(Vector3d(0.3 * u(rng), 0.3 * u(rng), 1.0));
    p += Vector3d(1e-3 + 1e-3 * u(rng), 1e-3 * u(rng), 1e-4 * u(rng));
  }
  const Path path = Path::from_points(pts, axes);
  const auto file = temp_file("roundtrip.csv");
  write_path_csv(path, file);
  const Path back = load_path_csv(file);
  std::filesystem::remove(file);
  ASSERT_EQ(back.num_points(), path.num_points());
  for (std::size_t i = 0; i < path.num_points(); ++i) {
    EXPECT_EQ(back.point(i), path.point(i)) << i;
    // Written axes are the normalised ones; renormalising may change the last bit.
    EXPECT_LE((back.axis(i) - path.axis(i)).norm(), 4e-16) << i;
  }
  EXPECT_EQ(format_path_csv(back).substr(0, 15), "x,y,z,nx,ny,nz\n");
  // Writing the reloaded path again gives the same points.
  const Path again = parse_path_csv(format_path_csv(back));
  EXPECT_EQ(again.points(), back.points());
}

TEST(PathCsv, ValidationErrorsNameTheLine) {
  const std::string h = "x,y,z,nx,ny,nz\n";  // line 1
  // Fewer than 2 points.
  expect_error("", {"at least 2 points", "got 0"});
  expect_error(h, {"at least 2 points", "got 0"});
  expect_error(h + "0,0,0,0,0,1\n", {"at least 2 points", "got 1"});
  // Duplicate consecutive points: both rows named.
  expect_error(h + "0,0,0,0,0,1\n1,0,0,0,0,1\n1,0,0,0,0,1\n",
               {"t.csv:4", "line 3", "line 4", "min_segment_length"});
  expect_error(h + "0,0,0,0,0,1\n1e-10,0,0,0,0,1\n", {"t.csv:3", "line 2", "line 3"});
  // NaN / Inf.
  expect_error(h + "0,0,0,0,0,1\nnan,0,0,0,0,1\n", {"t.csv:3", "row 1", "column 1", "non-finite"});
  expect_error(h + "0,0,0,0,0,1\n1,0,0,0,inf,1\n", {"t.csv:3", "column 5", "non-finite"});
  expect_error(h + "0,0,0,0,0,1\n1,0,-Inf,0,0,1\n", {"t.csv:3", "non-finite"});
  expect_error(h + "0,0,0,0,0,1\n1,0,1e999,0,0,1\n", {"t.csv:3", "out of the range"});
  // Text in numbers (including the first line when part of it is numeric).
  expect_error(h + "0,0,0,0,0,1\n1,0,0,0,zero,1\n", {"t.csv:3", "'zero' is not a number"});
  expect_error(h + "0,0,0,0,0,1\n1,0,0.5m,0,0,1\n", {"t.csv:3", "'0.5m' is not a number"});
  expect_error("0,0,abc,0,0,1\n1,0,0,0,0,1\n", {"t.csv:1", "'abc' is not a number"});
  expect_error(h + "0,0,0,0,0,1\n1,0,,0,0,1\n", {"t.csv:3", "column 3", "empty value"});
  expect_error(h + "0,0,0,0,0,1\nx,y,z,nx,ny,nz\n", {"t.csv:3", "not a number"});
  // Wrong column count.
  expect_error(h + "0,0,0,0,0,1\n1,0,0,0,1\n", {"t.csv:3", "5 columns, expected 6"});
  expect_error(h + "0,0,0,0,0,1\n1,0,0,0,0,1,7\n", {"t.csv:3", "7 columns, expected 6"});
  expect_error(h + "\n# c\n0,0,0,0,0,1\n1 0 0 0 0 1\n", {"t.csv:5", "1 columns"});
  expect_error("x,y,z\n0,0,0,0,0,1\n1,0,0,0,0,1\n", {"t.csv:1", "header has 3 columns"});
  // Zero-length axis.
  expect_error(h + "0,0,0,0,0,1\n1,0,0,0,0,0\n", {"t.csv:3", "line 3", "zero axis"});
  expect_error(h + "0,0,0,0,0,1\n1,0,0,0,0,1e-13\n", {"t.csv:3", "zero axis"});
  // Antiparallel consecutive axes: both rows named.
  expect_error(h + "0,0,0,0,0,1\n1,0,0,0,0,1\n2,0,0,0,0,-1\n",
               {"t.csv:4", "line 3", "line 4", "antiparallel"});
  // Mid axis along the segment.
  expect_error(h + "0,0,0,1,0,0\n1,0,0,1,0,0\n", {"t.csv:3", "mid axis"});
}

TEST(PathCsv, MissingFileIsAPathError) {
  const auto file = temp_file("does_not_exist.csv");
  try {
    (void)load_path_csv(file);
    ADD_FAILURE() << "no PathError";
  } catch (const PathError& e) {
    EXPECT_NE(std::string(e.what()).find(file.string()), std::string::npos) << e.what();
  }
  EXPECT_THROW(write_path_csv(Path::from_points({{0, 0, 0}, {1, 0, 0}}, {{0, 0, 1}, {0, 0, 1}}),
                              file / "sub" / "x.csv"),
               PathError);
}

TEST(PathCsv, LoadsAHundredThousandRows) {
  const auto file = temp_file("big.csv");
  {
    std::ofstream out(file);
    out << "x,y,z,nx,ny,nz\n";
    char buf[160];
    for (int i = 0; i < 100000; ++i) {
      const double t = 1e-4 * i;
      std::snprintf(buf, sizeof buf, "%.9f, %.9f, %.9f, %.6f, %.6f, 1\n", t,
                    0.01 * std::sin(50 * t), 0.001 * std::cos(30 * t), 0.1 * std::sin(t), 0.0);
      out << buf;
    }
  }
  const auto start = std::chrono::steady_clock::now();
  const Path path = load_path_csv(file);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::filesystem::remove(file);
  EXPECT_EQ(path.num_points(), 100000u);
  EXPECT_EQ(path.num_segments(), 99999u);
  EXPECT_GT(path.length(), 9.99);
  EXPECT_LT(seconds, 20.0);  // generous: sanitizers and a shared machine
  std::cout << "[ info ] 100k rows loaded in " << seconds << " s\n";
}

}  // namespace
