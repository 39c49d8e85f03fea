// The roll rule's kernel (core/engine/roll.h) on hand-computed cases: the
// circle of a roll, the wall and base ahead, the classification of a touching
// candidate, the arc's tangent midpoint, and the event search and its effect
// for a free step and for a roll that reaches its support's center height.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/deposition.h"
#include "core/engine/roll.h"
#include "core/random.h"

namespace silo {
namespace {

using engine::Contact;
using engine::Event;

struct Exact_double {
  using Real = double;
  static constexpr bool exact = true;
};
using Rule = engine::Roll_rule<Exact_double>;

// Records what Roll_rule::apply tells the engine.
struct Recorded {
  bool exited = false, moved = false, fell = false;
  double x = 0, y = 0;
  Support s1 = -7, s2 = -7;
  void exit() { exited = true; }
  void move(double nx, double ny) {
    moved = true;
    x = nx;
    y = ny;
  }
  void fall() { fell = true; }
  void set_s1(Support s) { s1 = s; }
  void set_s2(Support s) { s2 = s; }
};

// Disk 0 (r = 0.5) on the base at x = 5; disk 1 (r = 0.5) resting on it at
// angle `a` from the horizontal, on its right, in a box of width 10.
Packing roller_at(double a) {
  Packing p;
  p.container.width = 10;
  p.add_disk(5.0, 0.5, 0.5, support_base);
  p.add_disk(5.0 + std::cos(a), 0.5 + std::sin(a), 0.5, 0);
  return p;
}

TEST(RollRule, FrameWallAndBaseOfARollerRightOfItsSupport) {
  Packing p = roller_at(M_PI / 4);
  Deposition_options o;
  Rule rule(p, o);
  engine::Roll_event<double> e;
  EXPECT_EQ(rule.frame(1, 0, 5.0, e), 1);  // right of the support
  EXPECT_EQ(e.R, 1.0);
  EXPECT_NEAR(e.v.x, std::sqrt(0.5), 1e-15);
  EXPECT_NEAR(e.v.y, std::sqrt(0.5), 1e-15);
  // Moving right (clockwise): the right wall's line for the center is x = 9.5,
  // 9.5 - (5 + 0.7071...) = 3.7929 away; the circle of radius 1 about x = 5 does not reach it.
  const engine::Wall_ahead w = rule.wall_ahead(p.x[1], 0.5, -1);
  EXPECT_EQ(w.xw, 9.5);
  EXPECT_NEAR(w.gap, 4.5 - std::sqrt(0.5), 1e-15);
  EXPECT_FALSE(w.touching);
  EXPECT_FALSE(w.in_reach(5.0, 1.0));
  EXPECT_TRUE(w.in_reach(8.6, 1.0));  // |9.5 - 8.6| = 0.9 <= 1
  // The base level y = 0.5 for the center: 0.7071 above, and the support's center is on it (not below).
  const engine::Base_ahead b = rule.base_ahead(p.y[1], 0.5);
  EXPECT_NEAR(b.gap, std::sqrt(0.5), 1e-15);
  EXPECT_FALSE(b.touching);
  EXPECT_FALSE(b.in_reach(p.y[0]));
  EXPECT_TRUE(b.in_reach(0.4));
}

TEST(RollRule, TouchingCandidatesAheadBlockAndBehindAreLeft) {
  Packing p = roller_at(M_PI / 4);
  Deposition_options o;
  Rule rule(p, o);
  rule.set_bounds(1e-14, 0.5);
  engine::Roll_event<double> e;
  rule.frame(1, 0, 5.0, e);
  e.dir = -1;
  const double s = std::sqrt(0.5);
  const geo::Vec<double> t = Rule::tangent(e.v, 1.0, -1);  // clockwise: (v.y, -v.x) = (s, -s)
  EXPECT_NEAR(t.x, s, 1e-15);
  EXPECT_NEAR(t.y, -s, 1e-15);
  const auto& sa = rule.step_angle(e.R);
  EXPECT_EQ(sa.angle, o.delta);  // delta / R, R = 1
  const double xi = p.x[1], yi = p.y[1];
  // A disk touching the roller straight ahead (center at distance 1 along t): the roll goes into it.
  EXPECT_EQ(rule.classify(xi, yi, xi + t.x, yi + t.y, 1.0, e, t.x, t.y, sa), Contact::into);
  // Straight behind: the roll moves away from it, its crossings one at the start, one beyond the step.
  EXPECT_EQ(rule.classify(xi, yi, xi - t.x, yi - t.y, 1.0, e, t.x, t.y, sa), Contact::away);
  // Farther than a contact: its crossings are searched.
  EXPECT_EQ(rule.classify(xi, yi, xi + 1.5, yi, 1.0, e, t.x, t.y, sa), Contact::apart);
  // Touching at right angles to the motion (the cosine 0 up to rounding, at most 1e-9): not
  // moved into, whichever side of zero the rounded dot product falls.
  const Contact side = rule.classify(xi, yi, xi + s, yi + s, 1.0, e, t.x, t.y, sa);
  EXPECT_NE(side, Contact::into);
  // A direction tolerance below zero counts motions slightly away from a disk as into it too
  // (classify computes the cosine then): 100 degrees from the motion is into at -0.5, not at 1e-9.
  Deposition_options wide = o;
  wide.tolerances.direction = -0.5;
  Rule wide_rule(p, wide);
  wide_rule.set_bounds(1e-14, 0.5);
  const auto& wsa = wide_rule.step_angle(e.R);
  const double b = 100 * M_PI / 180, c = std::cos(b), d = std::sin(b);  // t turned by 100 degrees
  const double wx = c * t.x - d * t.y, wy = d * t.x + c * t.y;
  EXPECT_EQ(wide_rule.classify(xi, yi, xi + wx, yi + wy, 1.0, e, t.x, t.y, wsa), Contact::into);
  EXPECT_NE(rule.classify(xi, yi, xi + wx, yi + wy, 1.0, e, t.x, t.y, sa), Contact::into);
  // The arc's tangent midpoint: q(0) + (delta / 2) t.
  const engine::Arc_reach m = rule.arc_reach(5.0, 0.5, e, t.x, t.y);
  EXPECT_NEAR(m.mx, xi + 0.5 * o.delta * s, 1e-14);
  EXPECT_NEAR(m.my, yi - 0.5 * o.delta * s, 1e-14);
  EXPECT_TRUE(m.beyond(xi + 1.5, yi, 1.0, sa.arc_pad));   // 1.5 - 0.0022 from m: beyond 1 + pad
  EXPECT_FALSE(m.beyond(xi + 1.0, yi, 1.0, sa.arc_pad));  // within the arc's reach
}

TEST(RollRule, AFreeStepTurnsByDeltaOverR) {
  Packing p = roller_at(M_PI / 4);
  Deposition_options o;
  Rule rule(p, o);
  rule.set_bounds(1e-14, 0.5);
  engine::Growing_buffer<engine::Candidate> cand;
  cand.push_back({0, 0.0});  // the support only
  Rng rng(1, 0);
  const engine::Roll_event<double> e = rule.find_event(1, 0, 5.0, cand, rng);
  EXPECT_EQ(e.event, Event::step);
  EXPECT_EQ(e.blocker, -1);
  Recorded r;
  rule.apply(1, e, r);
  ASSERT_TRUE(r.moved);
  EXPECT_FALSE(r.fell || r.exited);
  EXPECT_NEAR(r.x, 5.0 + std::cos(M_PI / 4 - o.delta), 1e-14);
  EXPECT_NEAR(r.y, 0.5 + std::sin(M_PI / 4 - o.delta), 1e-14);
  EXPECT_EQ(r.s1, -7);  // the supports untouched
  EXPECT_EQ(r.s2, -7);
}

TEST(RollRule, ARollReachingTheSupportsCenterHeightStopsThereAndFalls) {
  // 0.003 above the horizontal, below the step's angle 0.0062: the roll ends
  // at the support's center height, at x = 5 + 1, and the disk starts to fall.
  Packing p = roller_at(0.003);
  Deposition_options o;
  Rule rule(p, o);
  rule.set_bounds(1e-14, 0.5);
  engine::Growing_buffer<engine::Candidate> cand;
  cand.push_back({0, 0.0});
  Rng rng(1, 0);
  const engine::Roll_event<double> e = rule.find_event(1, 0, 5.0, cand, rng);
  EXPECT_EQ(e.event, Event::support_end);
  EXPECT_NEAR(e.angle, 0.003, 1e-15);
  Recorded r;
  rule.apply(1, e, r);
  ASSERT_TRUE(r.moved);
  EXPECT_EQ(r.x, 6.0);
  EXPECT_EQ(r.y, 0.5);
  EXPECT_TRUE(r.fell);
}

}  // namespace
}  // namespace silo
