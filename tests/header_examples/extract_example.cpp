// Writes the worked example of a public header as a program, so that the test suite compiles
// and runs every example the headers show (docs must not drift from the API).
//   extract_example HEADER OUT c|cpp
// C++ headers: the indented lines ("//   ") of the header's opening comment. C headers: the
// indented lines (" *     ") of its opening comment block. The program includes the header and
// runs the lines as main's body from the source tree (examples name files relative to it).
#include <cstdio>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

int main(int argc, char** argv) {
  if (argc != 4 || (std::string(argv[3]) != "c" && std::string(argv[3]) != "cpp")) {
    std::cerr << "usage: extract_example HEADER OUT c|cpp\n";
    return 2;
  }
  const std::string header = argv[1];
  const bool c = std::string(argv[3]) == "c";
  std::ifstream in(header);
  if (!in) {
    std::cerr << "extract_example: cannot read " << header << "\n";
    return 1;
  }
  const std::string comment = c ? " *" : "//", indent = c ? " *     " : "//   ";
  std::vector<std::string> body;
  std::string line;
  bool opening = true;
  while (opening && std::getline(in, line)) {
    if (c && line.find("*/") != std::string::npos) opening = false;
    if (!c && line.rfind(comment, 0) != 0) opening = false;
    if (opening && line.rfind(indent, 0) == 0) body.push_back(line.substr(indent.size()));
  }
  if (body.empty()) {
    std::cerr << "extract_example: " << header << " has no worked example in its opening comment\n";
    return 1;
  }
  const std::string name = header.substr(header.find_last_of('/') + 1);
  std::ofstream out(argv[2]);
  out << "// Generated from the worked example of " << name << " by extract_example.\n";
  out << (c ? "#include <stdio.h>\n" : "#include <cstdio>\n") << "#include \"pushgn/" << name << "\"\n\n";
  out << (c ? "int main(void) {\n" : "int main() {\n");
  for (const std::string& l : body) out << "  " << l << "\n";
  out << "  return 0;\n}\n";
  if (!out) {
    std::cerr << "extract_example: cannot write " << argv[2] << "\n";
    return 1;
  }
  return 0;
}
