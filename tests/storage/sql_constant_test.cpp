// "Prepared statements only, no SQL assembled from input text": every SQL
// text passed to prepare()/execConstant()/sqlite3_* in storage/ and api/ is
// built from string literals and named constants (kName / queries::kName)
// only. This reads the sources and fails on any other operand (a variable,
// a function call such as std::to_string, a parameter), naming file:line.
// A deliberate exception must carry a "// sql-constant: why" comment on the line.

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

namespace {

struct Finding {
  std::string where, expr;
};

// The argument text of the call starting at `open` (index of '('), up to the
// matching ')' or the first top-level ','.
std::string firstArgument(const std::string& s, std::size_t open) {
  // Called at the '(' of a call, or at the ',' before a second argument.
  int depth = s[open] == ',' ? 1 : 0;
  bool in_str = false, raw = false;
  std::string raw_end;
  for (std::size_t i = s[open] == ',' ? open + 1 : open; i < s.size(); ++i) {
    const char c = s[i];
    if (in_str) {
      if (raw) {
        if (s.compare(i, raw_end.size(), raw_end) == 0) {
          in_str = false;
          i += raw_end.size() - 1;
        }
      } else if (c == '\\') {
        ++i;
      } else if (c == '"') {
        in_str = false;
      }
      continue;
    }
    if (c == 'R' && i + 1 < s.size() && s[i + 1] == '"') {
      const std::size_t paren = s.find('(', i + 2);
      raw_end = ")" + s.substr(i + 2, paren - i - 2) + "\"";
      in_str = raw = true;
      i = paren;
      continue;
    }
    if (c == '"') {
      in_str = true;
      raw = false;
      continue;
    }
    if (c == '(') ++depth;
    if (c == ')' && --depth == 0) return s.substr(open + 1, i - open - 1);
    if (c == ',' && depth == 1) return s.substr(open + 1, i - open - 1);
  }
  return s.substr(open + 1);
}

// Removes string literals (plain and raw), leaving the operands around them.
std::string withoutLiterals(const std::string& e) {
  std::string out;
  for (std::size_t i = 0; i < e.size(); ++i) {
    if (e[i] == 'R' && i + 1 < e.size() && e[i + 1] == '"') {
      const std::size_t paren = e.find('(', i + 2);
      const std::string end = ")" + e.substr(i + 2, paren - i - 2) + "\"";
      const std::size_t stop = e.find(end, paren);
      out += " LIT ";
      i = stop == std::string::npos ? e.size() : stop + end.size() - 1;
    } else if (e[i] == '"') {
      std::size_t j = i + 1;
      while (j < e.size() && e[j] != '"') j += e[j] == '\\' ? 2 : 1;
      out += " LIT ";
      i = j;
    } else {
      out += e[i];
    }
  }
  return out;
}

bool constantExpression(const std::string& expr) {
  std::string e = withoutLiterals(expr);
  // Allowed tokens: LIT, std::string( ... ), named constants kFoo / queries::kFoo / storage::queries::kFoo, '+'.
  e = std::regex_replace(e, std::regex(R"(std::string\s*\()"), " ( ");
  e = std::regex_replace(e, std::regex(R"(\b(storage::)?(queries::)?k[A-Z]\w*\b)"), " LIT ");
  // A condition choosing between constants is constant: nested ? "SAVEPOINT x" : "BEGIN IMMEDIATE".
  e = std::regex_replace(e, std::regex(R"(\w+\s*\?\s*LIT\s*:\s*LIT)"), " LIT ");
  e = std::regex_replace(e, std::regex(R"(\bLIT\b|[+()\s])"), "");
  return e.empty();
}

TEST(SqlText, EverySqlStringIsMadeOfConstants) {
  const std::filesystem::path root(OGNS_SOURCE_DIR);
  const std::regex call(R"((\.prepare|execConstant|sqlite3_exec|sqlite3_prepare_v[23]|\bStatement\s+\w+)\s*\()");
  std::vector<Finding> bad;
  int calls = 0;
  for (const char* dir : {"storage", "api"}) {
    for (const auto& entry : std::filesystem::recursive_directory_iterator(root / dir)) {
      const auto ext = entry.path().extension();
      if (ext != ".cpp" && ext != ".h") continue;
      std::ifstream in(entry.path());
      std::stringstream ss;
      ss << in.rdbuf();
      const std::string src = ss.str();
      for (auto it = std::sregex_iterator(src.begin(), src.end(), call); it != std::sregex_iterator(); ++it) {
        const std::size_t at = static_cast<std::size_t>(it->position());
        const std::size_t line_start = src.rfind('\n', at) + 1;
        const std::size_t line_end = src.find('\n', at);
        const std::string line = src.substr(line_start, line_end - line_start);
        // Declarations of the functions themselves, and marked exceptions.
        if (line.find("std::string_view sql)") != std::string::npos || line.find("const char* sql)") != std::string::npos ||
            line.find("sql-constant:") != std::string::npos) {
          continue;
        }
        std::string arg = firstArgument(src, at + static_cast<std::size_t>(it->length()) - 1);
        std::string call_name = it->str(1);
        if (call_name.rfind("sqlite3_", 0) == 0 || call_name.rfind("Statement", 0) == 0) {
          // The SQL is the second argument of sqlite3_exec / sqlite3_prepare / Statement name(db, sql).
          const std::size_t open = at + static_cast<std::size_t>(it->length()) - 1;
          const std::size_t comma = open + 1 + arg.size();
          if (comma >= src.size() || src[comma] != ',') continue;  // not a call with the SQL second
          // A function declared to return a Statement ("Statement f(Database& db, ...)") is not a call.
          if (arg.find('&') != std::string::npos || arg.find('*') != std::string::npos) continue;
          arg = firstArgument(src, comma);
        }
        ++calls;
        if (!constantExpression(arg)) {
          const auto line_no = std::count(src.begin(), src.begin() + static_cast<std::ptrdiff_t>(at), '\n') + 1;
          bad.push_back({entry.path().lexically_relative(root).string() + ":" + std::to_string(line_no), arg});
        }
      }
    }
  }
  EXPECT_GT(calls, 50);  // the scan found the code base's statements
  for (const Finding& f : bad) ADD_FAILURE() << f.where << ": SQL built from a non-constant: " << f.expr;
}

TEST(SqlText, TheCheckRecognisesNonConstants) {
  EXPECT_TRUE(constantExpression(R"("SELECT 1")"));
  EXPECT_TRUE(constantExpression(R"(std::string("SELECT ") + kCols + " FROM t WHERE id = ?")"));
  EXPECT_TRUE(constantExpression("queries::kInputsOfRun"));
  EXPECT_TRUE(constantExpression(R"(std::string("EXPLAIN QUERY PLAN ") + sql)") == false);
  EXPECT_FALSE(constantExpression(R"("SELECT * FROM t WHERE name = '" + name + "'")"));
  EXPECT_FALSE(constantExpression(R"("SELECT " + std::to_string(n))"));
  EXPECT_FALSE(constantExpression("where"));
  EXPECT_TRUE(constantExpression(R"(nested ? "RELEASE x" : "COMMIT")"));
  EXPECT_FALSE(constantExpression(R"(nested ? name : "COMMIT")"));
}

}  // namespace
