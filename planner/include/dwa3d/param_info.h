// ParamInfo: the one description of a configuration field (the Drake pattern). A parameter
// struct lists each field once, in
//   template <class Archive> void Serialize(Archive* a) { a->Visit(ParamInfo{...}, &field); }
// and every reader and writer of the struct is an Archive: the scenario YAML, `--set` and
// scenario.effective.yaml (sim/src/world), the case JSON of dwa3d-plan (planner/tools), the range
// checks of Validate() (CheckRanges below) and the generated reference (docs/parameters.md,
// dwa3d-plan --parameters). An Archive provides
//   template <class T> void Visit(const ParamInfo& info, T* value);
// for T = double, int, bool, Eigen::Vector3d (a range applies to each component), the enums with
// EnumValues (below) and, in the simulator's structs, std::string, std::filesystem::path and
// lists of numbers, points and strings (a range applies to each element).
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <filesystem>
#include <limits>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "dwa3d/validation.h"

namespace dwa3d {

struct ParamInfo {
  const char* name;  // the key in files, with its unit (v_max_x_mps)
  const char* unit;  // as printed ("m/s", "rad"); "" for none
  const char* doc;   // one line
  double min = -std::numeric_limits<double>::infinity();  // numbers: the valid range
  double max = std::numeric_limits<double>::infinity();
  bool min_exclusive = false;  // min < value rather than min <= value
  bool max_exclusive = false;  // value < max rather than value <= max
  // A planner limit beyond the range (the work or memory of one plan; docs/hardening.md).
  double limit = std::numeric_limits<double>::infinity();
  const char* old_name = nullptr;  // the key before it carried its unit: refused, naming `name`
  bool required = false;           // readers of files refuse a document without the key
  bool infinity_ok = false;        // +inf is a value (".inf": a gust that never ends)
};

// `info`, required (list elements whose fields have no sensible default: an interval's ends).
inline ParamInfo Required(ParamInfo info) {
  info.required = true;
  return info;
}

// Every value of an enum, for the archives (specialised beside each enum that a struct
// serializes, with ToString(E) giving each value's text).
template <class E>
struct EnumValues;

inline std::string ParamNumber(double v) {
  if (v == std::floor(v) && std::abs(v) < 1e15) return std::to_string(static_cast<long long>(v));
  std::ostringstream s;
  s << v;
  return s.str();
}

// The valid range as written in messages and the reference: "[0, 1]", "(0, 3600]", "> 0",
// "any".
inline std::string RangeText(const ParamInfo& info) {
  std::string r;  // appended, not "x" + string: GCC 12 warns falsely (-Wrestrict) on that
  if (!std::isinf(info.max)) {
    r.append(info.min_exclusive ? "(" : "[").append(ParamNumber(info.min)).append(", ");
    r.append(ParamNumber(info.max)).append(info.max_exclusive ? ")" : "]");
  } else if (!std::isinf(info.min)) {
    r.append(info.min_exclusive ? "> " : ">= ").append(ParamNumber(info.min));
  } else {
    r.append("any");
  }
  return r;
}

// What is wrong with `v` for `info` ("" when nothing): non-finite, outside the range, past the
// limit. The messages name the range as the Table gives it.
inline std::string RangeProblem(const ParamInfo& info, double v) {
  if (!std::isfinite(v) && !(info.infinity_ok && v > 0)) {
    return info.infinity_ok ? "must be a number or +inf" : "must be a finite number";
  }
  const bool low = info.min_exclusive ? !(v > info.min) : !(v >= info.min);
  const bool high = info.max_exclusive ? !(v < info.max) : !(v <= info.max);
  if (low || high) {
    const std::string range = RangeText(info);
    return (std::isinf(info.max) ? "must be " : "must be in ") + range + ", got " + ParamNumber(v);
  }
  if (v > info.limit) {
    return "must be at most " + ParamNumber(info.limit) + " " + info.unit +
           " (a planner limit), got " + ParamNumber(v);
  }
  return "";
}

// The archive of Validate(): one error (key: the field's name) per number outside its ParamInfo's
// range.
// With `limits` false it checks finiteness and ranges only (the limits come after the
// cross-field checks).
class CheckRanges {
 public:
  explicit CheckRanges(bool limits) : limits_(limits) {}
  void Visit(const ParamInfo& info, double* v) {
    ParamInfo i = info;
    if (!limits_) i.limit = std::numeric_limits<double>::infinity();
    const std::string problem = RangeProblem(i, *v);
    if (!problem.empty()) report.Error(info.name, problem);
  }
  void Visit(const ParamInfo& info, int* v) {
    double d = *v;
    Visit(info, &d);
  }
  void Visit(const ParamInfo& info, Eigen::Vector3d* v) {
    for (int k = 0; k < 3; ++k) {
      double c = (*v)[k];
      const std::size_t before = report.errors.size();
      Visit(info, &c);
      if (report.errors.size() != before) {
        report.errors.back().reason += " (component " + std::to_string(k) + ")";
        return;
      }
    }
  }
  void Visit(const ParamInfo& info, std::vector<double>* v) {
    for (std::size_t i = 0; i < v->size(); ++i) Element(info, i, &(*v)[i]);
  }
  void Visit(const ParamInfo& info, std::vector<Eigen::Vector3d>* v) {
    for (std::size_t i = 0; i < v->size(); ++i) Element(info, i, &(*v)[i]);
  }
  template <class T>
  void Visit(const ParamInfo&, T*) {}  // bools, enums, strings, paths: any value is in range

  ValidationReport report;

 private:
  // A list element's error names the element: "times_s.2".
  template <class T>
  void Element(const ParamInfo& info, std::size_t i, T* v) {
    const std::size_t before = report.errors.size();
    Visit(info, v);
    if (report.errors.size() != before) {
      report.errors.back().key.append(".").append(std::to_string(i));  // not "." + (-Wrestrict)
    }
  }
  bool limits_;
};

// CheckRanges over `value`'s Serialize (Serialize visits through a non-const this: hence the
// copy).
template <class T>
ValidationReport RangeReport(T value, bool limits = true) {
  CheckRanges ranges(limits);
  value.Serialize(&ranges);
  return std::move(ranges.report);
}

// The archive of the generated reference: one Markdown table row per field, "| key | unit |
// default | range | meaning |", the default being the value visited (Serialize a
// default-constructed struct).
class MarkdownRows {
 public:
  void Visit(const ParamInfo& info, double* v) { Row(info, ParamNumber(*v), Range(info)); }
  void Visit(const ParamInfo& info, bool* v) { Row(info, *v ? "true" : "false", "true, false"); }
  void Visit(const ParamInfo& info, int* v) {
    Row(info, std::to_string(*v), "whole numbers, " + Range(info));
  }
  void Visit(const ParamInfo& info, Eigen::Vector3d* v) {
    Row(info,
        "[" + ParamNumber(v->x()) + ", " + ParamNumber(v->y()) + ", " + ParamNumber(v->z()) + "]",
        RangeText(info) == "any" ? "3 numbers" : "3 numbers, each " + Range(info));
  }
  void Visit(const ParamInfo& info, std::string* v) {
    Row(info, v->empty() ? "\"\"" : std::string("`").append(*v).append("`"), "text");
  }
  void Visit(const ParamInfo& info, std::filesystem::path* v) {
    Row(info, v->empty() ? "none" : std::string("`").append(v->string()).append("`"),
        "a file (relative to the scenario)");
  }
  void Visit(const ParamInfo& info, std::vector<double>* v) {
    std::string value;
    for (double x : *v) value.append(value.empty() ? "" : ", ").append(ParamNumber(x));
    Row(info, "[" + value + "]",
        RangeText(info) == "any" ? "numbers" : "numbers, each " + Range(info));
  }
  void Visit(const ParamInfo& info, std::vector<std::string>* v) {
    std::string value;
    for (const std::string& x : *v) value.append(value.empty() ? "" : ", ").append(x);
    Row(info, "[" + value + "]", "a list of names");
  }
  void Visit(const ParamInfo& info, std::vector<Eigen::Vector3d>* v) {
    Row(info, v->empty() ? "[]" : std::to_string(v->size()) + " points",
        RangeText(info) == "any" ? "points [x, y, z]"
                                 : "points [x, y, z], each number " + Range(info));
  }
  template <class E>
  void Visit(const ParamInfo& info, E* v) {
    std::string choices;
    for (E e : EnumValues<E>::kAll)
      choices += (choices.empty() ? "" : ", ") + std::string(ToString(e));
    Row(info, ToString(*v), choices);
  }
  std::string rows;

 private:
  static std::string Range(const ParamInfo& info) {
    std::string r = RangeText(info);
    if (!std::isinf(info.limit)) {
      r.append("; at most ").append(ParamNumber(info.limit)).append(" (a planner limit)");
    }
    return r;
  }
  void Row(const ParamInfo& info, const std::string& value, const std::string& range) {
    rows += std::string("| `") + info.name + "` | " + (*info.unit ? info.unit : "") + " | " +
            (info.required ? "required" : value) + " | " + range + " | " + info.doc +
            (info.old_name ? std::string(" (was `") + info.old_name + "`)" : std::string()) +
            " |\n";
  }
};

}  // namespace dwa3d
