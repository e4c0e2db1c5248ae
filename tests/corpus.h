// The conformance corpus of ../shared/corpus (see corpus/README.md), for the tests that
// compare with it: its cases (expect/*.tsv, expect/*.parseonly and expect/next/*.tsv) and
// the reading of an expectation file.
#pragma once
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace hfx::corpus {

namespace fs = std::filesystem;

inline const fs::path kCorpus = (fs::path(HFX_SHARED_DIR) / "corpus").lexically_normal();

struct CorpusCase {
  std::string name;  // gtest-safe
  fs::path file;     // the expect/ file; empty for the "corpus missing" placeholder
};

// Shown by gtest instead of the struct's bytes.
inline void PrintTo(const CorpusCase& c, std::ostream* os) { *os << (c.file.empty() ? c.name : c.file.filename().string()); }

// gtest names may hold only letters, digits and '_'.
inline std::string sanitise(std::string s) {
  for (char& c : s)
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  return s;
}

// Every case: expect/*.tsv and *.parseonly, and expect/next/*.tsv (the cases added with the
// rules the reference states for object calls and hfA_RGBToHSV; part of the corpus).
inline std::vector<CorpusCase> list_cases() {
  std::vector<CorpusCase> cases;
  std::error_code ec;
  fs::path dir = kCorpus / "expect";
  if (!fs::is_directory(dir, ec)) return {{"corpus_missing", {}}};
  std::vector<fs::path> files;
  for (const fs::path& d : {dir, dir / "next"}) {
    if (!fs::is_directory(d, ec)) continue;
    for (const auto& entry : fs::directory_iterator(d, ec)) {
      const fs::path& p = entry.path();
      if (p.extension() == ".tsv" || p.extension() == ".parseonly") files.push_back(p);
    }
  }
  std::sort(files.begin(), files.end());
  std::map<std::string, int> seen;
  for (const fs::path& p : files) {
    std::string stem = p.filename().string();
    if (p.extension() == ".tsv") stem = p.stem().string();  // keep ".parseonly" in the name
    std::string name = sanitise(stem);
    if (int n = seen[name]++; n > 0) name += "_" + std::to_string(n + 1);
    cases.push_back({name, p});
  }
  if (cases.empty()) return {{"corpus_missing", {}}};
  return cases;
}

inline std::string read_text(const fs::path& p, bool& ok) {
  std::ifstream in(p, std::ios::binary);
  ok = static_cast<bool>(in);
  std::ostringstream s;
  if (ok) s << in.rdbuf();
  return s.str();
}

inline std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::string cur;
  std::istringstream in(s);
  while (std::getline(in, cur, sep)) out.push_back(cur);
  return out;
}

inline bool parse_doubles(const std::string& s, std::vector<double>& out) {
  out.clear();
  for (const std::string& item : split(s, ',')) {
    char* end = nullptr;
    double v = std::strtod(item.c_str(), &end);
    if (item.empty() || *end != '\0') return false;
    out.push_back(v);
  }
  return true;
}

inline std::string number_text(double v) {
  std::ostringstream s;
  s.precision(17);
  s << v;
  return s.str();
}

inline std::string point_text(const std::vector<double>& x) {
  std::ostringstream s;
  s.precision(17);
  s << "(";
  for (size_t i = 0; i < x.size(); ++i) s << (i ? ", " : "") << x[i];
  s << ")";
  return s.str();
}

// A case's header (line 1) and its rows.
struct Expectation {
  std::map<std::string, std::string> keys;  // model, object, a, dim, sdim, sin
  int dim = 0;
  int sdim = 0;
  struct Row {
    std::vector<double> x;
    bool err = false;
    std::string message;     // ERR rows
    std::vector<double> fs;  // f, s1..sk
    int line = 0;
  };
  std::vector<Row> rows;
};

// Reads an expect/ file; returns an empty string on success or what is wrong.
inline std::string read_expectation(const fs::path& file, bool parse_only, Expectation& e) {
  std::ifstream in(file);
  if (!in) return "cannot open " + file.string();
  std::string line;
  int lineno = 0;
  bool header_row_seen = false;
  while (std::getline(in, line)) {
    ++lineno;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (lineno == 1) {
      if (line.rfind("#", 0) != 0) return "line 1 is not a '# model=... object=...' header";
      std::istringstream words(line.substr(1));
      std::string w;
      while (words >> w) {
        size_t eq = w.find('=');
        if (eq != std::string::npos) e.keys[w.substr(0, eq)] = w.substr(eq + 1);
      }
      for (const char* k : {"model", "object", "a", "dim"})
        if (!e.keys.count(k)) return std::string("header has no '") + k + "=' key";
      e.dim = std::atoi(e.keys["dim"].c_str());
      e.sdim = e.keys.count("sdim") ? std::atoi(e.keys["sdim"].c_str()) : 1;
      if (e.dim <= 0) return "bad dim= in the header";
      continue;
    }
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> cells = split(line, '\t');
    if (!header_row_seen && !cells.empty() && !cells[0].empty() && cells[0][0] == 'x') {
      header_row_seen = true;  // the column names
      continue;
    }
    Expectation::Row row;
    row.line = lineno;
    if (static_cast<int>(cells.size()) < e.dim)
      return "line " + std::to_string(lineno) + ": fewer than " + std::to_string(e.dim) + " coordinates";
    auto number = [&](const std::string& c, double& v) {
      char* end = nullptr;
      v = std::strtod(c.c_str(), &end);
      return !c.empty() && *end == '\0';
    };
    for (int i = 0; i < e.dim; ++i) {
      double v;
      if (!number(cells[i], v)) return "line " + std::to_string(lineno) + ": bad coordinate '" + cells[i] + "'";
      row.x.push_back(v);
    }
    if (!parse_only) {
      if (static_cast<int>(cells.size()) > e.dim && cells[e.dim] == "ERR") {
        row.err = true;
        for (size_t i = e.dim + 1; i < cells.size(); ++i) row.message += (i > size_t(e.dim + 1) ? " " : "") + cells[i];
      } else {
        if (static_cast<int>(cells.size()) != e.dim + 1 + e.sdim)
          return "line " + std::to_string(lineno) + ": expected " + std::to_string(e.dim + 1 + e.sdim) +
                 " columns, found " + std::to_string(cells.size());
        for (size_t i = e.dim; i < cells.size(); ++i) {
          double v;
          if (!number(cells[i], v)) return "line " + std::to_string(lineno) + ": bad value '" + cells[i] + "'";
          row.fs.push_back(v);
        }
      }
    }
    e.rows.push_back(std::move(row));
  }
  if (lineno == 0) return "empty file";
  if (e.rows.empty()) return "no points";
  return "";
}

}  // namespace hfx::corpus
