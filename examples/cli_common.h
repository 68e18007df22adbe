// Shared by the command-line tools: progress on stderr and option parsing.
// (Printing lives here, never in the library.)
#ifndef REVISED_DELAUNAY_EXAMPLES_CLI_COMMON_H
#define REVISED_DELAUNAY_EXAMPLES_CLI_COMMON_H

#include <RevisedDelaunay/Errors.h>
#include <RevisedDelaunay/Mesher_visitor.h>

#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <string>
#include <vector>

namespace rd_cli {

/// Prints each stage and its progress to stderr; stays quiet when asked.
struct Stderr_progress_visitor : RevisedDelaunay::Default_mesher_visitor
{
  std::string tool;
  bool quiet = false;
  std::string prefix;  // e.g. the algorithm's name

  void on_stage_begin(const char* stage)
  {
    if(!quiet)
      std::cerr << "[" << tool << "] " << prefix << stage << " ..." << std::endl;
  }
  void on_stage_end(const char* stage, double seconds)
  {
    if(!quiet)
      std::cerr << "[" << tool << "] " << prefix << stage << ": " << seconds << " s" << std::endl;
  }
  /// One line per quarter of a stage, so the log stays readable.
  void on_progress(const char* stage, std::size_t done, std::size_t total)
  {
    if(quiet || total == 0)
      return;
    const int quarter = int(4 * done / total);
    if(stage != m_stage || quarter > m_quarter)
    {
      m_stage = stage;
      m_quarter = quarter;
      std::cerr << "[" << tool << "] " << prefix << stage << " " << 25 * quarter << "%" << std::endl;
    }
  }
  void on_notice(const std::string& text)
  {
    if(!quiet)
      std::cerr << "[" << tool << "] note: " << text << std::endl;
  }

private:
  std::string m_stage;
  int m_quarter = -1;
};

/// Parses a whole-string integer, or throws naming the option.
inline long parse_int(const std::string& option, const std::string& value)
{
  char* end = nullptr;
  const long v = std::strtol(value.c_str(), &end, 10);
  if(value.empty() || *end != '\0')
    throw RevisedDelaunay::Input_error(RevisedDelaunay::Input_error_kind::invalid_parameter,
                                       option + " expects an integer, got '" + value + "'");
  return v;
}

inline double parse_double(const std::string& option, const std::string& value)
{
  char* end = nullptr;
  const double v = std::strtod(value.c_str(), &end);
  if(value.empty() || *end != '\0')
    throw RevisedDelaunay::Input_error(RevisedDelaunay::Input_error_kind::invalid_parameter,
                                       option + " expects a number, got '" + value + "'");
  return v;
}

/// Thrown for a command line that does not parse: the tool prints its usage.
struct Usage_error : std::runtime_error
{
  using std::runtime_error::runtime_error;
};

/*!
 * Walks the arguments: `on(a, value)` for each argument `a`, where
 * `value()` takes the next argument as the option's value (a Usage_error if
 * there is none). `--help` and `-h` throw an empty Usage_error: the caller
 * prints its usage.
 */
template <class F>
void for_each_argument(int argc, char** argv, F&& on)
{
  const std::vector<std::string> args(argv + 1, argv + argc);
  for(std::size_t i = 0; i < args.size(); ++i)
  {
    const std::string& a = args[i];
    auto value = [&]() -> std::string {
      if(i + 1 >= args.size())
        throw Usage_error("option " + a + " needs a value");
      return args[++i];
    };
    if(a == "--help" || a == "-h")
      throw Usage_error("");
    on(a, value);
  }
}

} // namespace rd_cli

#endif // REVISED_DELAUNAY_EXAMPLES_CLI_COMMON_H
