// The revised Delaunay mesher against CGAL's Mesh_3 on femur, at g = 10, 20,
// 40; Mesh_3's sizes are set from h so that the tet counts are comparable
// (the counters say how close they are).
#include <RevisedDelaunay/compute_quality_3.h>
#include <RevisedDelaunay/read_surface.h>
#include <RevisedDelaunay/revised_delaunay_mesh_3.h>

#include <CGAL/Mesh_complex_3_in_triangulation_3.h>
#include <CGAL/Mesh_criteria_3.h>
#include <CGAL/Mesh_triangulation_3.h>
#include <CGAL/Polyhedral_mesh_domain_3.h>
#include <CGAL/make_mesh_3.h>

#include <benchmark/benchmark.h>

#include <map>
#include <string>

using namespace RevisedDelaunay;

namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Domain = CGAL::Polyhedral_mesh_domain_3<Surface_mesh_3, K>;
using Tr = CGAL::Mesh_triangulation_3<Domain, CGAL::Default, CGAL::Sequential_tag>::type;
using C3t3 = CGAL::Mesh_complex_3_in_triangulation_3<Tr>;
using Criteria = CGAL::Mesh_criteria_3<Tr>;

const Surface_mesh_3& femur()
{
  static const Surface_mesh_3 s = read_surface(std::string(RD_DATA_DIR) + "/meshes/femur.off");
  return s;
}

void set_quality(benchmark::State& state, const Quality_report& q, double seconds)
{
  state.counters["tets"] = double(q.output_tets);
  state.counters["tets_per_s"] = seconds > 0 ? double(q.output_tets) / seconds : 0;
  state.counters["min_dihedral"] = q.min_dihedral;
  state.counters["tets_below_5"] = double(q.slivers_min_dihedral_below_5);
  state.counters["facet_pres"] = q.facet_preservation;
  state.counters["volume_err"] = q.volume_error;
}

void BM_revised(benchmark::State& state)
{
  Revised_delaunay_options o;
  o.granularity = int(state.range(0));
  o.surface_mode = Surface_mode(state.range(1));
  Quality_report q;
  double seconds = 0;
  for(auto _ : state)
  {
    CGAL::Real_timer t;
    t.start();
    Mesh_result_3<> r = revised_delaunay_mesh_3(femur(), o);
    seconds = t.time();
    state.PauseTiming();
    Quality_options qo;
    qo.compute_hausdorff = false;
    q = compute_quality_3(r.mesh, &femur(), qo);
    state.ResumeTiming();
  }
  set_quality(state, q, seconds);
}

// Mesh_3 with cell_size ~ h and facet_size ~ h (the revised mesher's
// spacing), facet_distance h/10, radius-edge 3; then the optimizers Mesh_3
// runs by default (perturb and exude).
void BM_mesh_3(benchmark::State& state)
{
  const double h = granularity_spacing(femur(), int(state.range(0)));
  const double size = h * double(state.range(1)) / 100.0; // scale to match tet counts
  Quality_report q;
  double seconds = 0;
  for(auto _ : state)
  {
    CGAL::Real_timer t;
    t.start();
    Domain domain(femur());
    Criteria criteria(CGAL::parameters::facet_angle = 25, CGAL::parameters::facet_size = size,
                      CGAL::parameters::facet_distance = size / 10, CGAL::parameters::cell_radius_edge_ratio = 3,
                      CGAL::parameters::cell_size = size);
    C3t3 c3t3 = CGAL::make_mesh_3<C3t3>(domain, criteria);
    seconds = t.time();
    state.PauseTiming();
    // To our container, for the same quality measures.
    Tetrahedral_mesh_3<K> m;
    std::map<Tr::Vertex_handle, Index> id;
    for(auto c = c3t3.cells_in_complex_begin(); c != c3t3.cells_in_complex_end(); ++c)
    {
      Tetrahedral_mesh_3<K>::Cell cell;
      for(int i = 0; i < 4; ++i)
      {
        auto v = c->vertex(i);
        auto it = id.find(v);
        if(it == id.end())
        {
          it = id.emplace(v, Index(m.points.size())).first;
          m.points.push_back(K::Point_3(v->point().x(), v->point().y(), v->point().z()));
          m.input_vertex.push_back(no_index);
        }
        cell[i] = it->second;
      }
      if(CGAL::orientation(m.points[cell[0]], m.points[cell[1]], m.points[cell[2]], m.points[cell[3]]) ==
         CGAL::NEGATIVE)
        std::swap(cell[0], cell[1]);
      m.cells.push_back(cell);
    }
    m.update_adjacency();
    Quality_options qo;
    qo.compute_hausdorff = false;
    q = compute_quality_3(m, &femur(), qo);
    state.ResumeTiming();
  }
  set_quality(state, q, seconds);
}

} // namespace

// (granularity, surface mode: 0 none, 3 automatic)
BENCHMARK(BM_revised)->Args({10, 0})->Args({20, 0})->Args({40, 0})->Args({10, 3})->Args({20, 3})->Args({40, 3})
    ->Unit(benchmark::kMillisecond)->Iterations(1);
// (granularity, size as % of h)
BENCHMARK(BM_mesh_3)->Args({10, 100})->Args({20, 100})->Args({40, 100})->Args({10, 60})->Args({20, 60})
    ->Unit(benchmark::kMillisecond)->Iterations(1);

BENCHMARK_MAIN();
