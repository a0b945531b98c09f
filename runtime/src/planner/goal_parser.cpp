// Goal strings: "right_of(brown_box, orange_box) and near(brown_box, 2)".
#include <cctype>

#include "planner/relations.hpp"

namespace pushgn {
namespace {

constexpr RelationKind kKinds[] = {RelationKind::right_of,    RelationKind::left_of, RelationKind::behind,
                                   RelationKind::in_front_of, RelationKind::near,    RelationKind::apart};

class GoalParser {
 public:
  GoalParser(std::string_view text, const Scene& scene) : text_(text), scene_(scene) {}

  std::vector<Relation> parse() {
    std::vector<Relation> out;
    skip_space();
    if (pos_ == text_.size()) fail("the goal is empty");
    while (true) {
      out.push_back(relation());
      skip_space();
      if (pos_ == text_.size()) break;
      if (text_[pos_] == '&') {
        ++pos_;
      } else if (text_.substr(pos_, 3) == "and" && (pos_ + 3 == text_.size() || !ident_char(text_[pos_ + 3]))) {
        pos_ += 3;
      } else {
        fail("expected 'and' or '&' between relations at column " + column());
      }
      skip_space();
    }
    return out;
  }

 private:
  static bool ident_char(char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; }

  [[noreturn]] void fail(const std::string& why) const { throw Error("goal \"" + std::string(text_) + "\": " + why); }
  std::string column() const { return std::to_string(pos_ + 1); }

  void skip_space() {
    while (pos_ < text_.size() && std::isspace(static_cast<unsigned char>(text_[pos_]))) ++pos_;
  }

  void expect(char c, const std::string& after) {
    skip_space();
    if (pos_ >= text_.size() || text_[pos_] != c) {
      fail(std::string("expected '") + c + "' " + after + " at column " + column());
    }
    ++pos_;
  }

  Relation relation() {
    const std::size_t start = pos_;
    while (pos_ < text_.size() && ident_char(text_[pos_])) ++pos_;
    const std::string name(text_.substr(start, pos_ - start));
    if (name.empty()) fail("expected a relation name at column " + column());
    Relation r;
    bool known = false;
    for (RelationKind k : kKinds) {
      if (name == relation_name(k)) {
        r.kind = k;
        known = true;
      }
    }
    if (!known) {
      fail("unknown relation '" + name + "' (known: right_of, left_of, behind, in_front_of, near, apart)");
    }
    expect('(', "after '" + name + "'");
    r.subject = object(',');
    expect(',', "between the two objects of '" + name + "'");
    r.reference = object(')');
    expect(')', "to close '" + name + "'");
    if (r.subject == r.reference) fail("'" + name + "' relates object " + object_label(r.subject) + " to itself");
    return r;
  }

  // The object's label (pushgn::object_label), a name in quotes as the goal text writes it.
  std::string object_label(int i) const {
    const std::string label = pushgn::object_label(scene_, static_cast<std::size_t>(i));
    return scene_.objects[static_cast<std::size_t>(i)].name.empty() ? label : "'" + label + "'";
  }

  // An object reference up to `end` (',' or ')'): a name of the scene, else an index.
  int object(char end) {
    skip_space();
    const std::size_t start = pos_;
    while (pos_ < text_.size() && text_[pos_] != end && text_[pos_] != ')' && text_[pos_] != ',') ++pos_;
    std::size_t stop = pos_;
    while (stop > start && std::isspace(static_cast<unsigned char>(text_[stop - 1]))) --stop;
    const std::string token(text_.substr(start, stop - start));
    if (token.empty()) fail("expected an object name or index at column " + std::to_string(start + 1));
    int found = -1;
    for (int i = 0; i < static_cast<int>(scene_.objects.size()); ++i) {
      if (scene_.objects[i].name != token) continue;
      if (found >= 0) {
        fail("object name '" + token + "' is ambiguous (objects " + std::to_string(found) + " and " +
             std::to_string(i) + "); use an index");
      }
      found = i;
    }
    if (found >= 0) return found;
    bool digits = token.size() <= 9;
    for (char c : token) digits = digits && std::isdigit(static_cast<unsigned char>(c));
    if (digits) {
      const int index = std::stoi(token);
      if (index >= static_cast<int>(scene_.objects.size())) {
        fail("object index " + token + " out of range (the scene has " + std::to_string(scene_.objects.size()) +
             " objects)");
      }
      return index;
    }
    const std::size_t space = token.find_first_of(" \t");
    if (space != std::string::npos) {
      fail("expected '" + std::string(1, end) + "' after '" + token.substr(0, space) + "' at column " +
           std::to_string(start + space + 1));
    }
    std::string names;
    for (const Object& o : scene_.objects) {
      if (!o.name.empty()) names += (names.empty() ? "" : ", ") + o.name;
    }
    fail("unknown object '" + token + "' (objects: " + (names.empty() ? "none named" : names) + "; or an index 0-" +
         std::to_string(scene_.objects.size() - 1) + ")");
  }

  std::string_view text_;
  const Scene& scene_;
  std::size_t pos_ = 0;
};

}  // namespace

std::vector<Relation> parse_relations(std::string_view text, const Scene& scene) {
  if (scene.objects.empty()) throw Error("goal: the scene has no objects");
  return GoalParser(text, scene).parse();
}

Goal parse_goal(std::string_view text, const Scene& scene) {
  Goal goal;
  goal.relations = parse_relations(text, scene);
  return goal;
}

}  // namespace pushgn
