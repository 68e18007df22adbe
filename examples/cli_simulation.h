// Shared by rd_simulate and rd_compare: the simulation options on the
// command line and the fitness figures as a table or JSON.
#ifndef REVISED_DELAUNAY_EXAMPLES_CLI_SIMULATION_H
#define REVISED_DELAUNAY_EXAMPLES_CLI_SIMULATION_H

#include "cli_common.h"

#include <RevisedDelaunay/compute_simulation_fitness_3.h>

#include <cmath>
#include <iomanip>
#include <ostream>
#include <sstream>
#include <string>

namespace rd_cli {

/// "E,nu,rho" -> a material (each must parse; the library checks the ranges).
inline RevisedDelaunay::Soft_tissue_material parse_material(const std::string& text)
{
  RevisedDelaunay::Soft_tissue_material m;
  std::stringstream s(text);
  std::string e, nu, rho, extra;
  if(!std::getline(s, e, ',') || !std::getline(s, nu, ',') || !std::getline(s, rho, ',') || std::getline(s, extra))
    throw Usage_error("--material expects E,nu,rho (three numbers), got '" + text + "'");
  m.young_modulus = parse_double("--material E", e);
  m.poisson_ratio = parse_double("--material nu", nu);
  m.density = parse_double("--material rho", rho);
  return m;
}

inline RevisedDelaunay::Length_unit parse_unit(const std::string& u)
{
  using RevisedDelaunay::Length_unit;
  if(u == "m")
    return Length_unit::metre;
  if(u == "cm")
    return Length_unit::centimetre;
  if(u == "mm")
    return Length_unit::millimetre;
  throw Usage_error("--unit expects mm, cm or m, got '" + u + "'");
}

inline const char* unit_name(RevisedDelaunay::Length_unit u)
{
  switch(u)
  {
  case RevisedDelaunay::Length_unit::centimetre: return "cm";
  case RevisedDelaunay::Length_unit::millimetre: return "mm";
  default: return "m";
  }
}

inline std::string figure(double x, int digits = 4)
{
  if(!std::isfinite(x))
    return "n/a";
  std::ostringstream s;
  s << std::setprecision(digits) << x;
  return s.str();
}

inline std::string json_number(double x)
{
  if(!std::isfinite(x))
    return "null";
  std::ostringstream s;
  s << std::setprecision(17) << x;
  return s.str();
}

inline void print_fitness_table(std::ostream& os, const RevisedDelaunay::Simulation_fitness& f,
                                const RevisedDelaunay::Soft_tissue_material& m,
                                const RevisedDelaunay::Simulation_fitness_options& o)
{
  os << "| figure | value |\n|---|---|\n";
  os << "| material | E = " << m.young_modulus << " Pa, nu = " << m.poisson_ratio << ", rho = " << m.density
     << " kg/m^3; unit " << unit_name(o.unit) << " |\n";
  os << "| vertices / tets | " << f.vertices << " / " << f.tets << " |\n";
  os << "| critical time step (s) | " << figure(f.critical_time_step) << " |\n";
  std::ostringstream limiting;
  for(std::size_t i = 0; i < f.limiting_elements.size() && i < 5; ++i)
    limiting << (i ? ", " : "") << f.limiting_elements[i] << " (" << figure(100 * f.limiting_energy_share[i], 3)
             << "%)";
  os << "| tets that set it (energy share) | " << limiting.str() << " |\n";
  os << "| smallest element step (s) | " << figure(f.min_element_time_step) << " (tet " << f.min_element << ") |\n";
  os << "| median element step (s) | " << figure(f.median_element_time_step) << " |\n";
  os << "| bound the boundary forces (s) | " << figure(f.surface_time_step_bound) << " (smallest step / bound: "
     << figure(f.min_element_time_step / f.surface_time_step_bound, 3) << ") |\n";
  os << "| clamped vertices | " << f.clamped_vertices << " |\n";
  os << "| CG iterations | " << f.cg_iterations << (f.cg_converged ? "" : " (not converged)") << " |\n";
  os << "| CG relative residual | " << figure(f.cg_relative_residual, 3) << " |\n";
  os << "| largest displacement (m) | " << figure(f.max_displacement) << " |\n";
  os << "| condition number of the clamped stiffness | " << figure(f.condition_number) << " |\n";
  os << "| pushes (not at rest) | " << f.pushes << " (" << f.pushes_not_at_rest << ") |\n";
  os << "| tets inverted by the push | " << f.inverted_tets.size() << " (by " << f.pushes_inverting
     << " pushes) |\n";
  if(!f.inverting_vertices.empty())
  {
    os << "| pushed vertices that left them |";
    for(std::size_t k = 0; k < f.inverting_vertices.size() && k < 10; ++k)
      os << " " << f.inverting_vertices[k];
    os << (f.inverting_vertices.size() > 10 ? " ..." : "") << " |\n";
  }
  for(const auto& s : f.stage_times)
    os << "| time: " << s.first << " (s) | " << figure(s.second, 3) << " |\n";
}

inline void print_fitness_json(std::ostream& os, const RevisedDelaunay::Simulation_fitness& f,
                               const RevisedDelaunay::Soft_tissue_material& m,
                               const RevisedDelaunay::Simulation_fitness_options& o)
{
  auto list = [&](const auto& v) {
    std::ostringstream s;
    s << "[";
    for(std::size_t i = 0; i < v.size(); ++i)
      s << (i ? ", " : "") << json_number(double(v[i]));
    s << "]";
    return s.str();
  };
  os << "{\n";
  os << "  \"status\": \"" << RevisedDelaunay::to_string(f.status) << "\",\n";
  os << "  \"young_modulus\": " << json_number(m.young_modulus) << ",\n";
  os << "  \"poisson_ratio\": " << json_number(m.poisson_ratio) << ",\n";
  os << "  \"density\": " << json_number(m.density) << ",\n";
  os << "  \"unit\": \"" << unit_name(o.unit) << "\",\n";
  os << "  \"vertices\": " << f.vertices << ",\n  \"tets\": " << f.tets << ",\n";
  os << "  \"lambda_max\": " << json_number(f.lambda_max) << ",\n";
  os << "  \"critical_time_step\": " << json_number(f.critical_time_step) << ",\n";
  os << "  \"limiting_elements\": " << list(f.limiting_elements) << ",\n";
  os << "  \"limiting_energy_share\": " << list(f.limiting_energy_share) << ",\n";
  os << "  \"min_element_time_step\": " << json_number(f.min_element_time_step) << ",\n";
  os << "  \"min_element\": " << (f.min_element == RevisedDelaunay::no_index ? std::string("null")
                                                                             : std::to_string(f.min_element))
     << ",\n";
  os << "  \"median_element_time_step\": " << json_number(f.median_element_time_step) << ",\n";
  os << "  \"surface_time_step_bound\": " << json_number(f.surface_time_step_bound) << ",\n";
  os << "  \"clamped_vertices\": " << f.clamped_vertices << ",\n";
  os << "  \"cg_iterations\": " << f.cg_iterations << ",\n";
  os << "  \"cg_converged\": " << (f.cg_converged ? "true" : "false") << ",\n";
  os << "  \"cg_relative_residual\": " << json_number(f.cg_relative_residual) << ",\n";
  os << "  \"max_displacement\": " << json_number(f.max_displacement) << ",\n";
  os << "  \"stiffness_lambda_min\": " << json_number(f.stiffness_lambda_min) << ",\n";
  os << "  \"stiffness_lambda_max\": " << json_number(f.stiffness_lambda_max) << ",\n";
  os << "  \"condition_number\": " << json_number(f.condition_number) << ",\n";
  os << "  \"pushes\": " << f.pushes << ",\n";
  os << "  \"pushes_not_at_rest\": " << f.pushes_not_at_rest << ",\n";
  os << "  \"pushes_inverting\": " << f.pushes_inverting << ",\n";
  os << "  \"inverted_tets\": " << list(f.inverted_tets) << ",\n";
  os << "  \"inverting_vertices\": " << list(f.inverting_vertices) << ",\n";
  os << "  \"stage_seconds\": {";
  for(std::size_t i = 0; i < f.stage_times.size(); ++i)
    os << (i ? ", " : "") << "\"" << f.stage_times[i].first << "\": " << json_number(f.stage_times[i].second);
  os << "}\n}\n";
}

} // namespace rd_cli

#endif // REVISED_DELAUNAY_EXAMPLES_CLI_SIMULATION_H
