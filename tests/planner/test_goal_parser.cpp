// Goal strings: names, indices, conjunctions, and an error naming the problem for bad input.
#include <gtest/gtest.h>

#include "planner/planner_test_support.hpp"

namespace pushgn {
namespace {

using test::box;

Scene three() {
  return {{box("brown_box", 0, 0, 0.1, 0.1, 0.1), box("orange_box", 0.3, 0, 0.1, 0.1, 0.1),
           box("", 0, 0.3, 0.1, 0.1, 0.1)}};
}

std::string error_of(const std::string& goal, const Scene& scene = three()) {
  try {
    parse_relations(goal, scene);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(GoalParser, NamesIndicesAndConjunctions) {
  const Scene s = three();
  std::vector<Relation> r = parse_relations("right_of(brown_box, orange_box)", s);
  ASSERT_EQ(r.size(), 1u);
  EXPECT_EQ(r[0].kind, RelationKind::right_of);
  EXPECT_EQ(r[0].subject, 0);
  EXPECT_EQ(r[0].reference, 1);
  r = parse_relations("  near( 2 ,brown_box )and apart(orange_box,2) & in_front_of(0, 1) & behind(2,1) & left_of(1,0)",
                      s);
  ASSERT_EQ(r.size(), 5u);
  EXPECT_EQ(r[0].kind, RelationKind::near);
  EXPECT_EQ(r[0].subject, 2);
  EXPECT_EQ(r[0].reference, 0);
  EXPECT_EQ(r[1].kind, RelationKind::apart);
  EXPECT_EQ(r[2].kind, RelationKind::in_front_of);
  EXPECT_EQ(r[3].kind, RelationKind::behind);
  EXPECT_EQ(r[4].kind, RelationKind::left_of);
  EXPECT_EQ(relation_to_string(r[0], s), "near(2, brown_box)");
  const Goal g = parse_goal("left_of(1,0)", s);
  EXPECT_TRUE(g.stay_put);
  EXPECT_EQ(g.relations.size(), 1u);
}

TEST(GoalParser, NamesWinOverIndices) {
  const Scene s = {{box("1", 0, 0, 0.1, 0.1, 0.1), box("x", 0.3, 0, 0.1, 0.1, 0.1)}};
  const std::vector<Relation> r = parse_relations("near(x, 1)", s);
  EXPECT_EQ(r[0].reference, 0);
}

TEST(GoalParser, ErrorsNameTheProblem) {
  EXPECT_NE(error_of("rigth_of(brown_box, orange_box)").find("unknown relation 'rigth_of'"), std::string::npos);
  EXPECT_NE(error_of("rigth_of(brown_box, orange_box)").find("known: right_of"), std::string::npos);
  const std::string unknown = error_of("right_of(blue_box, orange_box)");
  EXPECT_NE(unknown.find("unknown object 'blue_box'"), std::string::npos) << unknown;
  EXPECT_NE(unknown.find("brown_box, orange_box"), std::string::npos) << unknown;
  EXPECT_NE(error_of("right_of(brown_box, 3)").find("index 3 out of range"), std::string::npos);
  EXPECT_NE(error_of("right_of(brown_box, brown_box)").find("to itself"), std::string::npos);
  EXPECT_NE(error_of("right_of(0, 0)").find("to itself"), std::string::npos);
  EXPECT_NE(error_of("right_of brown_box, orange_box").find("expected '('"), std::string::npos);
  EXPECT_NE(error_of("right_of(brown_box orange_box)").find("expected ','"), std::string::npos);
  EXPECT_NE(error_of("right_of(brown_box, orange_box").find("expected ')'"), std::string::npos);
  EXPECT_NE(error_of("right_of(, orange_box)").find("expected an object"), std::string::npos);
  EXPECT_NE(error_of("right_of(0,1) near(0,1)").find("expected 'and' or '&'"), std::string::npos);
  EXPECT_NE(error_of("right_of(0,1) and").find("expected a relation name"), std::string::npos);
  EXPECT_NE(error_of("").find("empty"), std::string::npos);
  EXPECT_NE(error_of("   ").find("empty"), std::string::npos);
  const Scene twins = {
      {box("box", 0, 0, 0.1, 0.1, 0.1), box("box", 0.3, 0, 0.1, 0.1, 0.1), box("c", 0, 0.3, 0.1, 0.1, 0.1)}};
  EXPECT_NE(error_of("near(box, c)", twins).find("ambiguous"), std::string::npos);
  // Every message quotes the goal.
  EXPECT_EQ(error_of("near(0, 7)").rfind("goal \"near(0, 7)\"", 0), 0u);
  EXPECT_NE(error_of("near(0, 99999999999999999999)").find("unknown object"), std::string::npos);
}

}  // namespace
}  // namespace pushgn
