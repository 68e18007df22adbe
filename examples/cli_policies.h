// The command-line tools' choice of the Delaunay core's policies: strings
// from the command line become one `Core_policies<...>` type, here and
// nowhere else (the library has no enum for them). Shared by every tool.
#ifndef REVISED_DELAUNAY_EXAMPLES_CLI_POLICIES_H
#define REVISED_DELAUNAY_EXAMPLES_CLI_POLICIES_H

#include <RevisedDelaunay/Delaunay_policies.h>

#include <stdexcept>
#include <string>

namespace RevisedDelaunay {
namespace cli {

/// The core's policies as the command line names them.
struct Policy_choice
{
  std::string predicates = "exact"; ///< exact | inexact
  std::string location = "walk";    ///< walk | grid
  std::string visibility = "auto";  ///< auto | on | off
};

/// A type carried as a value, to hand a policy type to a generic lambda.
template <class T>
struct Type_tag
{
  using type = T;
};

/// Whether `value` is one of the names `choices` (separated by '|').
inline bool is_choice(const std::string& value, const std::string& choices)
{
  return ("|" + choices + "|").find("|" + value + "|") != std::string::npos;
}

/*!
 * Calls `f(Type_tag<Core_policies<P, L, C>>())` with the policies `choice`
 * names. \throws std::invalid_argument for an unknown name.
 */
template <class F>
decltype(auto) with_core_policies(const Policy_choice& choice, F&& f)
{
  if(!is_choice(choice.predicates, "exact|inexact"))
    throw std::invalid_argument("unknown predicates '" + choice.predicates + "' (expected exact or inexact)");
  if(!is_choice(choice.location, "walk|grid"))
    throw std::invalid_argument("unknown location '" + choice.location + "' (expected walk or grid)");
  if(!is_choice(choice.visibility, "auto|on|off"))
    throw std::invalid_argument("unknown visibility '" + choice.visibility + "' (expected auto, on or off)");
  auto with_visibility = [&](auto pred, auto loc) -> decltype(auto) {
    using P = typename decltype(pred)::type;
    using L = typename decltype(loc)::type;
    if(choice.visibility == "on")
      return f(Type_tag<Core_policies<P, L, Visibility_check>>());
    if(choice.visibility == "off")
      return f(Type_tag<Core_policies<P, L, No_visibility_check>>());
    return f(Type_tag<Core_policies<P, L>>());
  };
  auto with_location = [&](auto pred) -> decltype(auto) {
    if(choice.location == "grid")
      return with_visibility(pred, Type_tag<Grid_location>());
    return with_visibility(pred, Type_tag<Walk_location>());
  };
  if(choice.predicates == "inexact")
    return with_location(Type_tag<Inexact_predicates>());
  return with_location(Type_tag<Exact_predicates>());
}

} // namespace cli
} // namespace RevisedDelaunay

#endif // REVISED_DELAUNAY_EXAMPLES_CLI_POLICIES_H
