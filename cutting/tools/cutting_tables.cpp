// Prints the cut state machine's tables as markdown, from the machine's own data.
//   cutting_tables                      print the tables to stdout
//   cutting_tables --update README.md   rewrite the generated block of README.md in place
#include <cstring>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include "state_tables_markdown.h"

int main(int argc, char** argv) {
  using namespace softcut::cutting;
  try {
    if (argc == 1) {
      write_state_tables_markdown(std::cout, cut_state_machine());
      return 0;
    }
    if (argc == 3 && std::strcmp(argv[1], "--update") == 0) {
      const std::filesystem::path path = argv[2];
      std::ifstream in(path);
      if (!in) throw std::runtime_error("cannot read " + path.string());
      std::stringstream document;
      document << in.rdbuf();
      const std::string updated = with_tables_replaced(document.str(), cut_state_machine());
      const std::filesystem::path temporary = path.string() + ".tmp";
      {
        std::ofstream out(temporary);
        out << updated;
        if (!out) throw std::runtime_error("cannot write " + temporary.string());
      }
      std::filesystem::rename(temporary, path);
      return 0;
    }
    std::cerr << "usage: cutting_tables [--update README.md]\n";
    return 2;
  } catch (const std::exception& error) {
    std::cerr << "cutting_tables: " << error.what() << "\n";
    return 1;
  }
}
