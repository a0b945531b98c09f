// SAX pass recording the line of every member and array element.
#include "io/json_locator.hpp"

#include <iterator>
#include <nlohmann/json.hpp>
#include <vector>

#include "pushgn/types.hpp"

namespace pushgn::detail {
namespace {

// A char iterator that counts the newlines it has moved past.
struct LineCountingIterator {
  using iterator_category = std::forward_iterator_tag;
  using value_type = char;
  using difference_type = std::ptrdiff_t;
  using pointer = const char*;
  using reference = const char&;

  const char* p = nullptr;
  long long* line = nullptr;

  reference operator*() const { return *p; }
  LineCountingIterator& operator++() {
    if (*p == '\n') ++*line;
    ++p;
    return *this;
  }
  LineCountingIterator operator++(int) {
    LineCountingIterator old = *this;
    ++*this;
    return old;
  }
  bool operator==(const LineCountingIterator& o) const { return p == o.p; }
};

class LineRecorder : public nlohmann::json_sax<nlohmann::json> {
 public:
  LineRecorder(const long long* line, std::map<std::string, long long>* lines) : line_(line), lines_(lines) {}

  bool null() override { return value(); }
  bool boolean(bool) override { return value(); }
  bool number_integer(number_integer_t) override { return value(); }
  bool number_unsigned(number_unsigned_t) override { return value(); }
  bool number_float(number_float_t, const string_t&) override { return value(); }
  bool string(string_t&) override { return value(); }
  bool binary(binary_t&) override { return value(); }
  bool start_object(std::size_t) override { return open(false); }
  bool end_object() override { return close(); }
  bool start_array(std::size_t) override { return open(true); }
  bool end_array() override { return close(); }
  bool key(string_t& k) override {
    stack_.back().path_of_value = child(stack_.back().path, k);
    lines_->emplace(stack_.back().path_of_value, *line_);
    return true;
  }
  bool parse_error(std::size_t, const std::string&, const nlohmann::detail::exception& ex) override {
    error_ = ex.what();
    return false;
  }
  const std::string& error() const { return error_; }

 private:
  struct Frame {
    bool array;
    std::size_t index = 0;
    std::string path, path_of_value;
  };
  // Path of the value starting now; array elements are numbered here.
  std::string here() {
    if (stack_.empty()) return "";
    Frame& f = stack_.back();
    if (!f.array) return f.path_of_value;
    std::string p = child(f.path, f.index++);
    lines_->emplace(p, *line_);
    return p;
  }
  bool value() {
    here();
    return true;
  }
  bool open(bool array) {
    std::string p = here();
    stack_.push_back({array, 0, p, p});
    return true;
  }
  bool close() {
    stack_.pop_back();
    return true;
  }

  const long long* line_;
  std::map<std::string, long long>* lines_;
  std::vector<Frame> stack_;
  std::string error_;
};

}  // namespace

JsonLocator::JsonLocator(std::string_view text, std::string source) : source_(std::move(source)) {
  long long line = 1;
  LineRecorder recorder(&line, &lines_);
  const LineCountingIterator first{text.data(), &line}, last{text.data() + text.size(), &line};
  if (!nlohmann::json::sax_parse(first, last, &recorder)) {
    throw Error(source_ + ":" + std::to_string(line) + ": invalid JSON: " + recorder.error());
  }
}

std::string JsonLocator::where(const std::string& path) const {
  std::string p = path;
  for (;;) {
    const auto it = lines_.find(p);
    if (it != lines_.end()) return source_ + ":" + std::to_string(it->second) + ": " + path;
    const std::size_t cut = p.find_last_of(".[");
    if (cut == std::string::npos) return source_ + ":1: " + path;
    p.resize(cut);
  }
}

}  // namespace pushgn::detail
