// The one registry of named products (policies, planners): built-in entries, run-time ones.
#include <gtest/gtest.h>

#include <atomic>
#include <string>
#include <thread>
#include <vector>

#include "eaae/core/error.hpp"
#include "eaae/core/registry.hpp"

namespace eaae {
namespace {

struct Shape {
  virtual ~Shape() = default;
  virtual double Area() const = 0;
};
struct Square : Shape {
  explicit Square(double side) : side_m(side) {}
  double Area() const override { return side_m * side_m; }
  double side_m;
};
struct Disc : Shape {
  explicit Disc(double r) : r_m(r) {}
  double Area() const override { return 3.0 * r_m * r_m; }  // a test's pi
  double r_m;
};

using Shapes = Registry<Shape, double>;

Shapes Builtin() {
  return Shapes("shape", {{"square", "four equal sides", Shapes::Of<Square>()},
                          {"disc", "round", Shapes::Of<Disc>()}});
}

TEST(Registry, MakesTheBuiltInsByNameAndNamesTheUnknown) {
  const Shapes r = Builtin();
  EXPECT_EQ(r.Names(), (std::vector<std::string>{"square", "disc"}));
  EXPECT_EQ(r.Make("square", 2.0)->Area(), 4.0);
  EXPECT_EQ(r.Make("disc", 1.0)->Area(), 3.0);
  EXPECT_EQ(r.Help(), "square (four equal sides), disc (round)");
  try {
    (void)r.Make("hexagon", 1.0);
    ADD_FAILURE() << "made an unknown shape";
  } catch (const ParameterError& e) {
    EXPECT_STREQ(e.what(), "unknown shape 'hexagon' (square, disc)");
  }
}

TEST(Registry, RunTimeEntriesFollowTheBuiltInsAndMayBeReplacedButNotShadow) {
  Shapes r = Builtin();
  r.Register("double", "twice the square",
             [](double s) { return std::make_unique<Square>(2 * s); });
  EXPECT_EQ(r.Names().back(), "double");
  EXPECT_EQ(r.Make("double", 1.0)->Area(), 4.0);
  r.Register("double", "replaced", [](double s) { return std::make_unique<Disc>(s); });
  EXPECT_EQ(r.Names().size(), 3u);
  EXPECT_EQ(r.Make("double", 1.0)->Area(), 3.0);
  EXPECT_EQ(r.Help(), Builtin().Help());  // the help lists the built-in ones
  EXPECT_THROW(r.Register("square", "", Shapes::Of<Disc>()), ParameterError);
  EXPECT_THROW(r.Register("", "", Shapes::Of<Disc>()), ParameterError);
  r.ClearRegistered();
  EXPECT_EQ(r.Names().size(), 2u);
  EXPECT_THROW((void)r.Make("double", 1.0), ParameterError);
}

TEST(Registry, RegisteringAndMakingFromFourThreadsAtOnceIsSafe) {
  Shapes r = Builtin();
  std::atomic<int> made{0};
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t) {
    threads.emplace_back([&, t] {
      const std::string name = "shape" + std::to_string(t);
      for (int k = 0; k < 200; ++k) {
        r.Register(name, "", [k](double s) { return std::make_unique<Square>(s + k); });
        if (r.Make(name, 0.0)->Area() == static_cast<double>(k * k)) ++made;
        (void)r.Make("square", 1.0);
      }
    });
  }
  for (std::thread& th : threads) th.join();
  EXPECT_EQ(made.load(), 800);
  EXPECT_EQ(r.Names().size(), 6u);
}

}  // namespace
}  // namespace eaae
