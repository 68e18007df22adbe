// Image input, balloon segmentation and the marching reference (issue 6).
#include <RevisedDelaunay/Image_inside_oracle_3.h>
#include <RevisedDelaunay/compute_quality_3.h>
#include <RevisedDelaunay/read_image.h>
#include <RevisedDelaunay/space_disassembling_mesh_3.h>
#include <RevisedDelaunay/surface_from_image.h>

#include "test_support.h"

#include <CGAL/Polygon_mesh_processing/compute_normal.h>
#include <CGAL/Polygon_mesh_processing/measure.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>

#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <fstream>
#include <string>
#include <vector>

#if defined(REVISED_DELAUNAY_HAS_NIFTI) && REVISED_DELAUNAY_HAS_NIFTI
#include <nifti1_io.h>
#endif

using namespace RevisedDelaunay;
namespace fs = std::filesystem;
namespace PMP = CGAL::Polygon_mesh_processing;

namespace {

// One directory per process (ctest runs each test in its own), removed when
// the process ends so that runs leave nothing in /tmp.
struct Scratch_dir
{
  fs::path path = fs::temp_directory_path() / ("rd_image_test_" + std::to_string(::getpid()));
  ~Scratch_dir()
  {
    std::error_code ignored;
    fs::remove_all(path, ignored);
  }
};

fs::path scratch_dir()
{
  static const Scratch_dir d;
  fs::create_directories(d.path);
  return d.path;
}

/// A labelled image: `label` inside the ellipsoid of semi-axes `axes` centred
/// in the grid, 0 elsewhere.
Voxel_image_3 ellipsoid_image(const std::array<double, 3>& axes, float label)
{
  Voxel_image_3 im;
  im.name = "'ellipsoid'";
  im.dims = {{44, 40, 30}};
  im.spacing = {{0.8, 0.9, 1.1}};
  im.origin = {{10, -5, 3}};
  im.voxel_type = "uint8";
  im.values.assign(im.size(), 0);
  for(std::size_t k = 0; k < im.dims[2]; ++k)
    for(std::size_t j = 0; j < im.dims[1]; ++j)
      for(std::size_t i = 0; i < im.dims[0]; ++i)
      {
        const std::size_t idx[3] = {i, j, k};
        double s = 0;
        for(int a = 0; a < 3; ++a)
        {
          const double c = 0.5 * double(im.dims[a] - 1) * im.spacing[a];
          const double d = (double(idx[a]) * im.spacing[a] - c) / axes[a];
          s += d * d;
        }
        if(s <= 1)
          im.values[im.index(i, j, k)] = label;
      }
  return im;
}

/// A labelled image with origin (1, 2, 3): `label` in the voxels of the index
/// box [lo, hi] (bounds included), 0 elsewhere.
Voxel_image_3 box_image(const char* name, const std::array<std::size_t, 3>& dims,
                        const std::array<double, 3>& spacing, const std::array<std::size_t, 3>& lo,
                        const std::array<std::size_t, 3>& hi, float label)
{
  Voxel_image_3 im;
  im.name = name;
  im.dims = dims;
  im.spacing = spacing;
  im.origin = {{1, 2, 3}};
  im.voxel_type = "uint8";
  im.values.assign(im.size(), 0);
  for(std::size_t k = lo[2]; k <= hi[2]; ++k)
    for(std::size_t j = lo[1]; j <= hi[1]; ++j)
      for(std::size_t i = lo[0]; i <= hi[0]; ++i)
        im.values[im.index(i, j, k)] = label;
  return im;
}

Image_segmentation_options label_options(long label)
{
  Image_segmentation_options o;
  o.label = label;
  return o;
}

long euler_of(const Surface_mesh_3& sm)
{
  return long(num_vertices(sm)) - long(num_edges(sm)) + long(num_faces(sm));
}

/// Writes a little-endian uint16 INR file by hand (header padded to 256 bytes).
void write_inr(const fs::path& path, const std::array<int, 3>& dims, const std::array<double, 3>& spacing,
               const std::array<double, 3>& origin, const std::vector<std::uint16_t>& values, int vdim = 1)
{
  std::string h = "#INRIMAGE-4#{\nXDIM=" + std::to_string(dims[0]) + "\nYDIM=" + std::to_string(dims[1]) +
                  "\nZDIM=" + std::to_string(dims[2]) + "\nVDIM=" + std::to_string(vdim) +
                  "\nTYPE=unsigned fixed\nPIXSIZE=16 bits\nCPU=decm\nVX=" + std::to_string(spacing[0]) +
                  "\nVY=" + std::to_string(spacing[1]) + "\nVZ=" + std::to_string(spacing[2]) +
                  "\nTX=" + std::to_string(origin[0]) + "\nTY=" + std::to_string(origin[1]) +
                  "\nTZ=" + std::to_string(origin[2]) + "\n";
  h.append(252 - h.size(), '\n');
  h += "##}\n";
  std::ofstream out(path, std::ios::binary);
  out << h;
  for(std::uint16_t v : values)
    out.put(char(v & 0xff)).put(char(v >> 8));
}

template <class F>
Input_error_kind error_kind(F&& f, std::string* message = nullptr)
{
  try
  {
    f();
  }
  catch(const Input_error& e)
  {
    if(message)
      *message = e.what();
    return e.kind();
  }
  ADD_FAILURE() << "no Input_error thrown";
  return Input_error_kind::invalid_parameter;
}

} // namespace

TEST(ImageInput, InrRoundTripKeepsSpacingOriginAndValues)
{
  const fs::path p = scratch_dir() / "grid.inr";
  std::vector<std::uint16_t> values(3 * 4 * 5);
  for(std::size_t i = 0; i < values.size(); ++i)
    values[i] = std::uint16_t(1000 + 7 * i);
  write_inr(p, {{3, 4, 5}}, {{0.5, 0.75, 2.0}}, {{-10, 20.5, 3}}, values);
  const Voxel_image_3 im = read_image(p.string());
  EXPECT_EQ(im.dims, (std::array<std::size_t, 3>{{3, 4, 5}}));
  EXPECT_DOUBLE_EQ(im.spacing[0], 0.5);
  EXPECT_DOUBLE_EQ(im.spacing[1], 0.75);
  EXPECT_DOUBLE_EQ(im.spacing[2], 2.0);
  EXPECT_DOUBLE_EQ(im.origin[0], -10);
  EXPECT_DOUBLE_EQ(im.origin[1], 20.5);
  EXPECT_DOUBLE_EQ(im.origin[2], 3);
  EXPECT_EQ(im.voxel_type, "uint16");
  EXPECT_TRUE(im.integral);
  EXPECT_EQ(im.value(2, 3, 4), float(1000 + 7 * (2 + 3 * (3 + 4 * 4))));
  EXPECT_EQ(im.value(1, 0, 0), 1007.f);
}

TEST(ImageInput, BadFilesGiveClearErrors)
{
  const fs::path d = scratch_dir();
  std::string msg;
  EXPECT_EQ(error_kind([&] { read_image((d / "missing.inr").string()); }, &msg), Input_error_kind::missing_file);
  EXPECT_NE(msg.find("missing.inr"), std::string::npos) << msg;
  EXPECT_EQ(error_kind([&] { read_image((d / "x.png").string()); }), Input_error_kind::unknown_format);
  {
    std::ofstream((d / "garbage.inr").string()) << "this is not an image at all\n";
  }
  EXPECT_EQ(error_kind([&] { read_image((d / "garbage.inr").string()); }, &msg), Input_error_kind::unreadable_file);
  EXPECT_NE(msg.find("garbage.inr"), std::string::npos) << msg;
  {
    std::ofstream((d / "empty.inr").string());
  }
  EXPECT_EQ(error_kind([&] { read_image((d / "empty.inr").string()); }), Input_error_kind::empty_input);
  // a vector image (3 values per voxel) is an unsupported voxel type
  write_inr(d / "vector.inr", {{2, 2, 2}}, {{1, 1, 1}}, {{0, 0, 0}}, std::vector<std::uint16_t>(24, 1), 3);
  EXPECT_EQ(error_kind([&] { read_image((d / "vector.inr").string()); }, &msg), Input_error_kind::unknown_format);
  EXPECT_NE(msg.find("voxel type"), std::string::npos) << msg;
  EXPECT_TRUE(is_image_path("a/b/liver.INR.gz"));
  EXPECT_TRUE(is_image_path("brain.nii.gz"));
  EXPECT_FALSE(is_image_path("femur.off"));
}

#if defined(REVISED_DELAUNAY_HAS_NIFTI) && REVISED_DELAUNAY_HAS_NIFTI
TEST(ImageInput, NiftiSpacingOriginAndFlippedAxis)
{
  const fs::path p = scratch_dir() / "synthetic.nii.gz";
  const int dims[8] = {3, 5, 4, 3, 1, 1, 1, 1};
  nifti_image* nim = nifti_make_new_nim(dims, DT_INT16, 1);
  ASSERT_NE(nim, nullptr);
  nim->dx = nim->pixdim[1] = 0.5f;
  nim->dy = nim->pixdim[2] = 0.7f;
  nim->dz = nim->pixdim[3] = 1.2f;
  // sform: x runs backwards (as in radiological RAS/LPS conventions)
  nim->sform_code = 1;
  for(int r = 0; r < 4; ++r)
    for(int c = 0; c < 4; ++c)
      nim->sto_xyz.m[r][c] = 0;
  nim->sto_xyz.m[0][0] = -0.5f, nim->sto_xyz.m[0][3] = 30;
  nim->sto_xyz.m[1][1] = 0.7f, nim->sto_xyz.m[1][3] = -4;
  nim->sto_xyz.m[2][2] = 1.2f, nim->sto_xyz.m[2][3] = 2;
  nim->sto_xyz.m[3][3] = 1;
  std::int16_t* data = static_cast<std::int16_t*>(nim->data);
  data[1 + 5 * (2 + 4 * 1)] = 42; // file voxel (1,2,1): world x = 30 - 0.5 = 29.5
  ASSERT_EQ(nifti_set_filenames(nim, p.string().c_str(), 0, 1), 0);
  nifti_image_write(nim);
  nifti_image_free(nim);
  ASSERT_TRUE(fs::exists(p));

  const Voxel_image_3 im = read_image(p.string());
  EXPECT_EQ(im.dims, (std::array<std::size_t, 3>{{5, 4, 3}}));
  EXPECT_NEAR(im.spacing[0], 0.5, 1e-6);
  EXPECT_NEAR(im.spacing[1], 0.7, 1e-6);
  EXPECT_NEAR(im.spacing[2], 1.2, 1e-6);
  EXPECT_NEAR(im.origin[0], 30 - 0.5 * 4, 1e-5); // the flipped axis starts at its last voxel
  EXPECT_NEAR(im.origin[1], -4, 1e-6);
  EXPECT_NEAR(im.origin[2], 2, 1e-6);
  EXPECT_EQ(im.voxel_type, "int16");
  EXPECT_FALSE(im.notices.empty());
  // the marked voxel keeps its world position
  std::size_t found = 0;
  for(std::size_t k = 0; k < 3; ++k)
    for(std::size_t j = 0; j < 4; ++j)
      for(std::size_t i = 0; i < 5; ++i)
        if(im.value(i, j, k) == 42)
        {
          ++found;
          EXPECT_NEAR(im.coordinate(0, double(i)), 29.5, 1e-5);
          EXPECT_NEAR(im.coordinate(1, double(j)), -4 + 1.4, 1e-5);
          EXPECT_NEAR(im.coordinate(2, double(k)), 3.2, 1e-5);
        }
  EXPECT_EQ(found, 1u);
}
#endif

// The fit's field keeps what the smoothing erases: a sheet one voxel thick
// (a slab, plus a one-voxel rim sticking out of it) stays above 0.5 at voxel
// resolution and its level 0.5 is at the midpoint between inside and outside
// centres; the smoothed mask drops the rim under 0.5, which is where the
// fine region of the fit's re-meshing is.
TEST(ImageSegmentation, SharpFieldKeepsOneVoxelRims)
{
  internal::Label_volume v;
  v.n = {{20, 20, 20}};
  v.spacing = {{0.6, 0.6, 1.3}};
  v.mask.assign(v.size(), 0);
  for(long k = 6; k <= 13; ++k)
    for(long j = 6; j <= 13; ++j)
      for(long i = 6; i <= (k == 9 ? 16 : 11); ++i) // slice 9 sticks out by 5 voxels
        v.mask[std::size_t(v.id(i, j, k))] = 1, ++v.count;
  const std::vector<float> sharp = internal::sharp_indicator(v, 1.5);
  const std::vector<float> smooth = internal::smoothed_mask(v, 1.0);
  const auto at = [&](const auto& f, long i, long j, long k) { return f[std::size_t(v.id(i, j, k))]; };
  EXPECT_GT(at(sharp, 15, 9, 9), 0.5f);  // inside the rim
  EXPECT_LT(at(sharp, 15, 9, 10), 0.5f); // just above it
  EXPECT_LT(at(sharp, 17, 9, 9), 0.5f);  // beyond its tip
  EXPECT_LT(at(smooth, 15, 9, 9), 0.5f); // the smoothing erased it
  // the level 0.5 of the trilinear interpolant at the midpoint beyond the
  // rim's tip (the two centres there are each other's nearest)
  const internal::Field_sampler f(v, sharp);
  std::array<double, 3> g;
  EXPECT_NEAR(f(v.point(16, 9, 9) + internal::Volume_kernel::Vector_3(0.3, 0, 0), g), 0.5, 1e-6);
  EXPECT_LT(g[0], 0); // decreasing outward
  const std::vector<std::uint8_t> fine = internal::thin_feature_region(v, smooth, 1.0, 2.0);
  EXPECT_EQ(int(at(fine, 15, 9, 9)), 1);
  EXPECT_EQ(int(at(fine, 3, 3, 3)), 0);  // far from it
  EXPECT_EQ(int(at(fine, 8, 8, 12)), 0); // deep inside, where field and label agree
}

TEST(ImageSegmentation, BalloonRecoversEllipsoidVolume)
{
  const std::array<double, 3> axes{{14, 11, 12}};
  const Voxel_image_3 im = ellipsoid_image(axes, 3);
  Image_segmentation_report r;
  const Surface_mesh_3 sm = rd_test::segment_image(im, label_options(3), &r);
  const double analytic = 4.0 / 3.0 * CGAL_PI * axes[0] * axes[1] * axes[2];
  const double volume = CGAL::to_double(PMP::volume(sm));
  EXPECT_NEAR(volume / analytic, 1.0, 0.02) << "volume " << volume << " analytic " << analytic;
  EXPECT_TRUE(CGAL::is_closed(sm));
  EXPECT_FALSE(PMP::does_self_intersect(sm));
  EXPECT_EQ(euler_of(sm), 2); // a sphere
  EXPECT_EQ(r.euler_characteristic, 1);
  EXPECT_EQ(r.components, 1u);
  // all vertices near the ellipsoid
  const double c[3] = {10 + 0.5 * 43 * 0.8, -5 + 0.5 * 39 * 0.9, 3 + 0.5 * 29 * 1.1};
  for(auto v : vertices(sm))
  {
    const auto& p = sm.point(v);
    const double s = std::sqrt(std::pow((p.x() - c[0]) / axes[0], 2) + std::pow((p.y() - c[1]) / axes[1], 2) +
                               std::pow((p.z() - c[2]) / axes[2], 2));
    EXPECT_NEAR(s, 1.0, 0.1);
  }
  const Segmentation_measures m = measure_segmentation(sm, im, label_options(3));
  EXPECT_GE(m.min_angle, 20.0);
  EXPECT_LE(m.hausdorff_voxels, 1.5);

  // deterministic: the same image gives the same surface
  const Surface_mesh_3 again = rd_test::segment_image(im, label_options(3));
  ASSERT_EQ(num_vertices(again), num_vertices(sm));
  for(auto v : vertices(sm))
    ASSERT_EQ(again.point(v), sm.point(v));
}

// The pull to the label boundary moves a surface that misses two layers of
// a box of voxels (its label -> surface distance is 2 voxels) onto the box,
// keeping it closed, manifold and free of self-intersections.
TEST(ImageSegmentation, PullMovesTheSurfaceOntoTheLabelBoundary)
{
  const Voxel_image_3 label = box_image("'box'", {{20, 20, 20}}, {{0.6, 0.6, 1.3}}, {{6, 6, 6}}, {{13, 13, 13}}, 1),
                      shorter = box_image("'box'", {{20, 20, 20}}, {{0.6, 0.6, 1.3}}, {{6, 6, 6}}, {{11, 13, 13}}, 1);
  Image_segmentation_options o = label_options(1);
  Image_segmentation_report r1, r2;
  const internal::Organ organ = internal::prepare_organ(label, o, r1);
  const internal::Organ missing = internal::prepare_organ(shorter, o, r2);
  internal::Iso_surface_report ir;
  Surface_mesh_3 sm = internal::iso_surface(missing.volume, 0.0, ir);
  const Segmentation_measures before = measure_segmentation(sm, label, o);
  EXPECT_NEAR(before.label_to_surface, 2.0, 1e-9);
  const Boundary_pull_report p = internal::pull_to_label_boundary(sm, organ.volume, 1.0, 5, 0.3, 22.0);
  EXPECT_GT(p.far_label_before, 0u);
  EXPECT_EQ(p.far_label_after, 0u);
  EXPECT_GE(p.rounds, 1);
  const Segmentation_measures after = measure_segmentation(sm, label, o);
  EXPECT_TRUE(after.closed);
  EXPECT_TRUE(after.manifold);
  EXPECT_FALSE(after.self_intersecting);
  EXPECT_EQ(euler_of(sm), 2);
  EXPECT_LE(after.label_to_surface, 1.0) << "surface -> label " << after.surface_to_label;
  EXPECT_LE(after.surface_to_label, 1.0);
  EXPECT_NEAR(after.volume_error, 0, 0.1);
}

TEST(ImageSegmentation, MarchingReferenceIsClosedWithTheLabelVolume)
{
  const std::array<double, 3> axes{{14, 11, 12}};
  const Voxel_image_3 im = ellipsoid_image(axes, 3);
  Image_segmentation_options o = label_options(3);
  o.method = "marching";
  const Surface_mesh_3 sm = rd_test::segment_image(im, o);
  EXPECT_TRUE(CGAL::is_closed(sm));
  EXPECT_FALSE(PMP::does_self_intersect(sm));
  EXPECT_EQ(euler_of(sm), 2);
  const Segmentation_measures m = measure_segmentation(sm, im, o);
  EXPECT_NEAR(m.volume_error, 0, 0.03);
}

TEST(ImageSegmentation, BadLabelsAndSeedsGiveClearErrors)
{
  const Voxel_image_3 im = ellipsoid_image({{14, 11, 12}}, 3);
  std::string msg;
  EXPECT_EQ(error_kind([&] { rd_test::segment_image(im, label_options(7)); }, &msg), Input_error_kind::empty_input);
  EXPECT_NE(msg.find("label 7"), std::string::npos) << msg;
  EXPECT_NE(msg.find("values present: 0, 3"), std::string::npos) << msg;
  EXPECT_EQ(error_kind([&] { rd_test::segment_image(im, Image_segmentation_options{}); }), Input_error_kind::invalid_parameter);
  Image_segmentation_options o = label_options(3);
  o.seed_point = std::array<double, 3>{{10.5, -4.5, 3.5}}; // a corner voxel, background
  EXPECT_EQ(error_kind([&] { rd_test::segment_image(im, o); }, &msg), Input_error_kind::invalid_parameter);
  EXPECT_NE(msg.find("outside the organ"), std::string::npos) << msg;
  o.seed_point = std::array<double, 3>{{-100, 0, 0}};
  EXPECT_EQ(error_kind([&] { rd_test::segment_image(im, o); }, &msg), Input_error_kind::invalid_parameter);
  o = label_options(3);
  o.method = "snake";
  EXPECT_EQ(error_kind([&] { rd_test::segment_image(im, o); }), Input_error_kind::invalid_parameter);

  // a torus (genus 1) is refused: a balloon is a sphere
  Voxel_image_3 torus = im;
  for(std::size_t k = 0; k < im.dims[2]; ++k)
    for(std::size_t j = 0; j < im.dims[1]; ++j)
      for(std::size_t i = 0; i < im.dims[0]; ++i)
      {
        const double x = double(i) - 21.5, y = double(j) - 19.5, z = double(k) - 14.5;
        const double rho = std::sqrt(x * x + y * y) - 12;
        torus.values[torus.index(i, j, k)] = (rho * rho + z * z <= 16) ? 1.f : 0.f;
      }
  EXPECT_EQ(error_kind([&] { rd_test::segment_image(torus, label_options(1)); }, &msg), Input_error_kind::invalid_parameter);
  EXPECT_NE(msg.find("genus 0"), std::string::npos) << msg;
}

TEST(ImageSegmentation, GrayLevelThresholdAndWindow)
{
  Voxel_image_3 im = ellipsoid_image({{14, 11, 12}}, 1);
  im.integral = false;
  im.voxel_type = "float32";
  for(float& v : im.values)
    v = v > 0 ? 180.f : 20.f; // bright organ on a dark background
  Image_segmentation_options o;
  o.threshold = 100;
  o.method = "marching";
  Image_segmentation_report r1;
  rd_test::segment_image(im, o, &r1);
  Image_segmentation_options w;
  w.window = std::array<double, 2>{{150, 200}};
  w.method = "marching";
  Image_segmentation_report r2;
  rd_test::segment_image(im, w, &r2);
  EXPECT_EQ(r1.voxels, r2.voxels);
  EXPECT_GT(r1.voxels, 1000u);
  w.window = std::array<double, 2>{{300, 400}};
  EXPECT_EQ(error_kind([&] { rd_test::segment_image(im, w); }), Input_error_kind::empty_input);
}

/// Triangle quality and smoothness of a surface, without the checks of
/// measure_segmentation() (its self-intersection test is most of its cost
/// on the 1.2 million triangles of the liver's iso-surface).
struct Triangle_quality
{
  double min_angle = 180, mean_min_angle = 0, below_30 = 0, mean_normal_angle = 0;
};

Triangle_quality triangle_quality(const Surface_mesh_3& sm)
{
  Triangle_quality q;
  for(auto f : faces(sm))
  {
    const double a = internal::smallest_angle(sm, f);
    q.min_angle = std::min(q.min_angle, a);
    q.mean_min_angle += a;
    q.below_30 += a < 30;
  }
  q.mean_min_angle /= double(num_faces(sm));
  q.below_30 /= double(num_faces(sm));
  for(auto e : edges(sm))
  {
    const auto h = halfedge(e, sm);
    const auto n1 = PMP::compute_face_normal(face(h, sm), sm), n2 = PMP::compute_face_normal(face(opposite(h, sm), sm), sm);
    q.mean_normal_angle += std::acos(std::max(-1.0, std::min(1.0, n1 * n2))) * 180 / CGAL_PI;
  }
  q.mean_normal_angle /= double(num_edges(sm));
  return q;
}

// The acceptance criteria of issue 6 on CGAL's liver.inr.gz (label 255),
// on `im`: the whole image, or a crop of it.
void expect_liver_criteria(const Voxel_image_3& im)
{
  Image_segmentation_options o = label_options(255);
  Image_segmentation_report r;
  const Surface_mesh_3 balloon = rd_test::segment_image(im, o, &r);
  // sample-capped: each side is sampled at its vertices, whose spacing on
  // the label boundary (its triangles are under a voxel) is what matters
  const Segmentation_measures b = measure_segmentation(balloon, im, o, 60000);
  EXPECT_TRUE(b.closed);
  EXPECT_TRUE(b.manifold);
  EXPECT_FALSE(b.self_intersecting);
  EXPECT_EQ(euler_of(balloon), 2);
  EXPECT_LE(std::abs(b.volume_error), 0.03) << b.volume << " vs " << b.label_volume;
  ::testing::Test::RecordProperty("hausdorff_voxels", std::to_string(b.hausdorff_voxels));
  EXPECT_LE(b.hausdorff_voxels, 1.5) << "surface -> label " << b.surface_to_label << ", label -> surface "
                                     << b.label_to_surface;
  EXPECT_GE(b.min_angle, 20.0);
  EXPECT_GT(r.balloon.pull.far_label_before, 0u); // the pull had work to do here

  // the raw marching surface of the balloon's organ (largest component, the
  // label's mask), as issue 6 compares it: the paper's Fig. 4.b, before the
  // remeshing `method = "marching"` now applies (which is not what is
  // compared here)
  internal::Iso_surface_report ir;
  Image_segmentation_report rm;
  Image_segmentation_options om = o;
  om.check_topology = false;
  const internal::Organ organ = internal::prepare_organ(im, om, rm);
  const Surface_mesh_3 marching = internal::iso_surface(organ.volume, 0.0, ir);
  ASSERT_TRUE(CGAL::is_closed(marching));
  const Triangle_quality m = triangle_quality(marching);
  EXPECT_GT(b.min_angle, m.min_angle);
  EXPECT_GT(b.mean_min_angle, m.mean_min_angle);
  EXPECT_LT(b.below_30, m.below_30);
  EXPECT_LT(b.mean_normal_angle, m.mean_normal_angle); // smoother

  // the mesher gives a valid tet mesh from the balloon surface
  Space_disassembling_options so;
  so.granularity = 12;
  const Mesh_result_3<> result = space_disassembling_mesh_3(balloon, so);
  ASSERT_EQ(result.status, Mesh_status::success);
  const Quality_report q = compute_quality_3(result.mesh, &balloon);
  EXPECT_TRUE(q.validity.is_valid());
}

/// The liver image, or nothing if libcgal-demo's data is missing.
std::optional<Voxel_image_3> liver_image()
{
  const std::string path = RD_DATA_DIR "/images/liver.inr.gz";
  if(!fs::exists(path))
    return std::nullopt;
  Voxel_image_3 im = read_image(path);
  EXPECT_EQ(im.voxel_type, "uint8");
  EXPECT_NEAR(im.spacing[2], 1.3333, 1e-3);
  return im;
}

// In CI: the same criteria, with the same thresholds, on a crop of the liver
// image: voxels [54, 150) x [38, 140) x [33, 147), the low-x, low-y part of
// label 255's bounding box [54, 388) x [38, 317) x [33, 147) (450k of its 3.16M
// voxels, cut flat by the crop on two sides), which takes some 15 s.
TEST(ImageSegmentation, LiverCropMeetsTheIssueCriteria)
{
  const std::optional<Voxel_image_3> full = liver_image();
  if(!full)
    GTEST_SKIP() << "liver.inr.gz is missing (install libcgal-demo)";
  const std::array<std::size_t, 3> lo{{54, 38, 33}}, hi{{150, 140, 147}};
  Voxel_image_3 crop = *full;
  for(int a = 0; a < 3; ++a)
  {
    crop.dims[a] = hi[a] - lo[a];
    crop.origin[a] = full->origin[a] + double(lo[a]) * full->spacing[a];
  }
  crop.values.assign(crop.size(), 0);
  for(std::size_t k = lo[2]; k < hi[2]; ++k)
    for(std::size_t j = lo[1]; j < hi[1]; ++j)
      for(std::size_t i = lo[0]; i < hi[0]; ++i)
        crop.values[crop.index(i - lo[0], j - lo[1], k - lo[2])] = full->value(i, j, k);
  expect_liver_criteria(crop);
}

// The whole liver: about 130 s with assertions on, so not in ctest's default
// run (scripts/demo meshes the whole liver). Run it with
// --gtest_also_run_disabled_tests --gtest_filter='*Liver*'.
TEST(ImageSegmentation, DISABLED_LiverBalloonMeetsTheIssueCriteria)
{
  const std::optional<Voxel_image_3> full = liver_image();
  if(!full)
    GTEST_SKIP() << "liver.inr.gz is missing (install libcgal-demo)";
  expect_liver_criteria(*full);
}

namespace {

/// A float image of the field `f(x, y, z)` (world coordinates) sampled at the
/// voxel centres: a gray-level image whose level sets are known exactly.
template <class F>
Voxel_image_3 gray_image(const F& f, const std::array<std::size_t, 3>& dims, const std::array<double, 3>& spacing)
{
  Voxel_image_3 im;
  im.name = "'gray'";
  im.dims = dims;
  im.spacing = spacing;
  im.origin = {{0, 0, 0}};
  im.voxel_type = "float32";
  im.integral = false;
  im.values.assign(im.size(), 0);
  for(std::size_t k = 0; k < dims[2]; ++k)
    for(std::size_t j = 0; j < dims[1]; ++j)
      for(std::size_t i = 0; i < dims[0]; ++i)
        im.values[im.index(i, j, k)] = float(f(double(i) * spacing[0], double(j) * spacing[1], double(k) * spacing[2]));
  return im;
}

/// Intensity 100 - 10 d, d the distance to a torus's core circle (radius 12,
/// centre (20, 20, 14)): the level 60 is the torus of tube radius 4.
Voxel_image_3 torus_gray_image()
{
  return gray_image(
    [](double x, double y, double z) {
      const double rho = std::hypot(x - 20, y - 20) - 12;
      return 100 - 10 * std::hypot(rho, z - 14);
    },
    {{41, 41, 29}}, {{1.0, 1.0, 1.0}});
}

/// A hollow ball: intensity 100 between radii 6 and 12 about (16, 16, 16),
/// falling off linearly (20 per unit) on either side; level 90 is the shell
/// between radii 5.5 and 12.5.
Voxel_image_3 hollow_ball_image()
{
  return gray_image(
    [](double x, double y, double z) {
      const double r = std::sqrt((x - 16) * (x - 16) + (y - 16) * (y - 16) + (z - 16) * (z - 16));
      return 100 - 20 * std::max({0.0, 6 - r, r - 12});
    },
    {{33, 33, 33}}, {{1.0, 1.0, 1.1}});
}

Image_segmentation_options threshold_options(double t, const char* method = "marching")
{
  Image_segmentation_options o;
  o.threshold = t;
  o.method = method;
  return o;
}

} // namespace

TEST(ImageIsoSurface, GrayVerticesLieOnTheTrilinearLevel)
{
  const Voxel_image_3 im = torus_gray_image();
  Image_segmentation_report r;
  // 60.5: no sample is at the level (a crossing at a sample is kept 1% of the edge from it)
  const internal::Organ organ = internal::prepare_organ(im, threshold_options(60.5), r);
  ASSERT_FALSE(organ.volume.intensity.empty());
  std::vector<internal::Volume_kernel::Point_3> points;
  std::vector<std::array<std::size_t, 3>> triangles;
  internal::marching_tetrahedra(organ.volume, points, triangles);
  ASSERT_GT(points.size(), 1000u);
  const internal::Field_sampler f(organ.volume, organ.volume.intensity);
  // the trilinear interpolant, not the linear one of each tet: exact up to
  // bisection, but for crossings within 1% of an edge from a sample, kept
  // there (a triangle must not degenerate): off by at most 1% of an edge
  std::size_t exact = 0;
  double worst = 0;
  for(const auto& p : points)
  {
    std::array<double, 3> g;
    const double r = std::abs(f(p, g) - 60.5);
    exact += r < 1e-6;
    worst = std::max(worst, r / std::sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]));
  }
  EXPECT_GT(double(exact), 0.95 * double(points.size()));
  EXPECT_LT(worst, 0.015); // voxels (unit spacing)
  // and the vertices are near the torus itself (the samples are exact, the
  // interpolant between them is not: within a fraction of a voxel)
  double far = 0;
  for(const auto& p : points)
    far = std::max(far, std::abs(std::hypot(std::hypot(p.x() - 20, p.y() - 20) - 12, p.z() - 14) - 3.95));
  EXPECT_LT(far, 0.25);
}

TEST(ImageIsoSurface, AnyGenusThroughMarchingAndTheBalloonNamesIt)
{
  const Voxel_image_3 im = torus_gray_image();
  std::string msg;
  EXPECT_EQ(error_kind([&] { rd_test::segment_image(im, threshold_options(60, "balloon")); }, &msg),
            Input_error_kind::invalid_parameter);
  EXPECT_NE(msg.find("not genus 0"), std::string::npos) << msg;
  EXPECT_NE(msg.find("--segmentation marching"), std::string::npos) << msg;

  Image_segmentation_report r;
  const Surface_mesh_3 sm = rd_test::segment_image(im, threshold_options(60, "auto"), &r);
  EXPECT_EQ(r.method, "marching");
  ASSERT_FALSE(r.notices.empty());
  EXPECT_NE(r.notices[0].find("the marching iso-surface is used"), std::string::npos) << r.notices[0];
  EXPECT_TRUE(CGAL::is_closed(sm));
  EXPECT_FALSE(PMP::does_self_intersect(sm));
  EXPECT_EQ(euler_of(sm), 0); // genus 1
  EXPECT_GT(r.iso.edge_length, 0); // remeshed
  EXPECT_LT(r.iso.max_vertex_distance, 1e-3);
  const Segmentation_measures m = measure_segmentation(sm, im, threshold_options(60));
  const double exact = 2 * CGAL_PI * CGAL_PI * 12 * 16; // 2 pi^2 R r^2
  EXPECT_NEAR(m.reference_volume, exact, 0.02 * exact);
  EXPECT_NEAR(m.volume, m.reference_volume, 0.02 * m.reference_volume);
  EXPECT_LE(m.hausdorff_voxels, 1.0) << m.surface_to_label << " " << m.label_to_surface;
  EXPECT_GE(m.min_angle, 10.0);
}

TEST(ImageIsoSurface, NestedShellsAreKeptAndOrientedByDepth)
{
  const Voxel_image_3 im = hollow_ball_image();
  Image_segmentation_report r;
  const Surface_mesh_3 sm = rd_test::segment_image(im, threshold_options(90), &r);
  std::vector<std::size_t> component(num_faces(sm));
  EXPECT_EQ(PMP::connected_components(sm, CGAL::make_property_map(component)), 2u);
  const double exact = 4.0 / 3.0 * CGAL_PI * (12.5 * 12.5 * 12.5 - 5.5 * 5.5 * 5.5);
  const double volume = PMP::volume(sm); // the inner shell faces into the cavity: outer minus inner
  EXPECT_NEAR(volume, exact, 0.02 * exact);
  bool nested_notice = false;
  for(const std::string& n : r.notices)
    nested_notice |= n.find("inside another") != std::string::npos;
  EXPECT_TRUE(nested_notice);

  // the Space-Disassembling mesh of it has the cavity empty
  Space_disassembling_options so;
  so.granularity = 12;
  const Mesh_result_3<> result = space_disassembling_mesh_3(sm, so);
  ASSERT_EQ(result.status, Mesh_status::success);
  EXPECT_TRUE(check_validity(result.mesh).is_valid());
  for(const auto& t : result.mesh.cells)
  {
    double c[3] = {0, 0, 0};
    for(auto v : t)
    {
      c[0] += result.mesh.points[v].x() / 4, c[1] += result.mesh.points[v].y() / 4, c[2] += result.mesh.points[v].z() / 4;
    }
    EXPECT_GT(std::sqrt((c[0] - 16) * (c[0] - 16) + (c[1] - 16) * (c[1] - 16) + (c[2] - 16) * (c[2] - 16)), 5.0);
  }
}

TEST(ImageIsoSurface, SpecksAreDroppedAndBubblesFilledWithNotices)
{
  const Voxel_image_3 im = gray_image(
    [](double x, double y, double z) {
      const double big = 10 - std::sqrt((x - 12) * (x - 12) + (y - 12) * (y - 12) + (z - 12) * (z - 12));
      const double speck = 0.8 - std::sqrt((x - 27) * (x - 27) + (y - 27) * (y - 27) + (z - 27) * (z - 27));
      const double bubble = std::sqrt((x - 9) * (x - 9) + (y - 12) * (y - 12) + (z - 12) * (z - 12)) - 0.8;
      return std::max(std::min(big, bubble), speck);
    },
    {{31, 31, 31}}, {{1, 1, 1}});
  Image_segmentation_report r;
  const Surface_mesh_3 sm = rd_test::segment_image(im, threshold_options(0), &r);
  EXPECT_EQ(r.iso.components, 3u);
  EXPECT_EQ(r.iso.dropped_components, 1u); // the speck: its volume is taken away
  EXPECT_EQ(r.iso.filled_cavities, 1u);    // the bubble: its volume is added
  EXPECT_GT(r.iso.dropped_volume, 0);
  EXPECT_GT(r.iso.filled_volume, 0);
  EXPECT_LT(r.iso.filled_volume, 8);
  std::vector<std::size_t> component(num_faces(sm));
  EXPECT_EQ(PMP::connected_components(sm, CGAL::make_property_map(component)), 1u);
  bool dropped = false, filled = false;
  for(const std::string& n : r.notices)
  {
    dropped |= n.find("1 of 3 iso-surface components enclose fewer than") != std::string::npos;
    filled |= n.find("1 of 3 iso-surface components are cavities") != std::string::npos;
  }
  EXPECT_TRUE(dropped);
  EXPECT_TRUE(filled);
  Image_segmentation_options keep = threshold_options(0);
  keep.min_component_voxels = 0;
  Image_segmentation_report rk;
  const Surface_mesh_3 all = rd_test::segment_image(im, keep, &rk);
  EXPECT_EQ(rk.iso.dropped_components + rk.iso.filled_cavities, 0u);
  std::vector<std::size_t> c2(num_faces(all));
  EXPECT_EQ(PMP::connected_components(all, CGAL::make_property_map(c2)), 3u);
}

TEST(ImageIsoSurface, ListLabelsGivesVoxelsComponentsShellsAndGenus)
{
  Voxel_image_3 im = ellipsoid_image({{3, 3, 3}}, 1); // label 1: a ball about voxel (21.5, 19.5, 14.5)
  for(std::size_t k = 0; k < im.dims[2]; ++k)
    for(std::size_t j = 0; j < im.dims[1]; ++j)
      for(std::size_t i = 0; i < im.dims[0]; ++i)
      {
        const double x = double(i), y = double(j), z = double(k);
        const double rho = std::hypot(x - 33, y - 29) - 6;
        if(rho * rho + (z - 15) * (z - 15) <= 6.25)
          im.values[im.index(i, j, k)] = 2; // label 2: a torus
        const double r = std::sqrt((x - 8) * (x - 8) + (y - 30) * (y - 30) + (z - 15) * (z - 15));
        if(r <= 6 && r >= 3)
          im.values[im.index(i, j, k)] = 3; // label 3: a hollow ball
        if((i == 2 || i == 41) && j == 2 && k == 2)
          im.values[im.index(i, j, k)] = 4; // label 4: two single voxels
      }
  const std::vector<Image_selection_summary> labels = list_labels(im);
  ASSERT_EQ(labels.size(), 4u);
  EXPECT_EQ(labels[0].selection, "label 1");
  EXPECT_EQ(labels[0].genus, 0);
  EXPECT_EQ(labels[0].shells, 1u);
  EXPECT_EQ(labels[1].genus, 1);
  EXPECT_EQ(labels[1].components, 1u);
  EXPECT_EQ(labels[1].euler_characteristic, 0);
  EXPECT_EQ(labels[2].shells, 2u);
  EXPECT_EQ(labels[2].components, 1u);
  EXPECT_EQ(labels[2].euler_characteristic, 2); // one cavity
  EXPECT_EQ(labels[3].voxels, 2u);
  EXPECT_EQ(labels[3].components, 2u);
  EXPECT_EQ(labels[3].shells, 2u);
  std::size_t total = 0;
  for(float v : im.values)
    total += v == 2;
  EXPECT_EQ(labels[1].voxels, total);
  std::string msg;
  EXPECT_EQ(error_kind([&] { list_labels(torus_gray_image()); }, &msg), Input_error_kind::invalid_parameter);
  EXPECT_NE(msg.find("not labels"), std::string::npos) << msg;
  const Image_selection_summary t = summarize_selection(torus_gray_image(), threshold_options(60));
  EXPECT_EQ(t.genus, 1);
  EXPECT_EQ(t.shells, 1u);
}

// The skull of issue 17: CGAL's skull_2.9.inr (64^3 float32, voxels of
// 3.94 x 3.94 x 3.65 mm) at the iso-value 2.9, as CGAL's Mesh_3 example takes it.
TEST(ImageIsoSurface, SkullIsoSurfaceAndSpaceDisassemblingFromTheImage)
{
  const std::string path = RD_DATA_DIR "/images/skull_2.9.inr";
  if(!fs::exists(path))
    GTEST_SKIP() << path << " is missing (install libcgal-demo)";
  const Voxel_image_3 im = read_image(path);
  Image_segmentation_options o = threshold_options(2.9, "auto");
  Image_segmentation_report r;
  const Surface_mesh_3 sm = rd_test::segment_image(im, o, &r);
  EXPECT_EQ(r.method, "marching");
  EXPECT_EQ(r.euler_characteristic, 0);
  EXPECT_TRUE(CGAL::is_closed(sm));
  EXPECT_FALSE(PMP::does_self_intersect(sm));
  EXPECT_EQ(euler_of(sm), -4); // one shell of genus 3
  const Segmentation_measures m = measure_segmentation(sm, im, o);
  RecordProperty("hausdorff_voxels", std::to_string(m.hausdorff_voxels));
  RecordProperty("volume_error", std::to_string(m.volume_error));
  EXPECT_LE(std::abs(m.volume_error), 0.02) << m.volume << " vs " << m.reference_volume;
  EXPECT_LE(m.hausdorff_voxels, 1.0) << m.surface_to_label << " " << m.label_to_surface;
  // the reference volume is the trilinear one, not the voxels' (they differ by 2.7% here)
  EXPECT_GT(std::abs(m.reference_volume - m.label_volume), 0.01 * m.label_volume);

  // Space-Disassembling straight from the image and on the iso-surface: both embedded
  Space_disassembling_options so;
  so.granularity = 20;
  const auto oracle = make_image_inside_oracle_3(im, o);
  const Mesh_result_3<> direct = space_disassembling_mesh_3_with_oracle(oracle, so);
  ASSERT_EQ(direct.status, Mesh_status::success);
  EXPECT_TRUE(check_validity(direct.mesh).is_valid());
  const Mesh_result_3<> on_surface = space_disassembling_mesh_3(sm, so);
  ASSERT_EQ(on_surface.status, Mesh_status::success);
  EXPECT_TRUE(check_validity(on_surface.mesh).is_valid());
  double v_direct = 0, v_surface = 0;
  for(const auto& t : direct.mesh.cells)
    v_direct += CGAL::volume(direct.mesh.points[t[0]], direct.mesh.points[t[1]], direct.mesh.points[t[2]],
                             direct.mesh.points[t[3]]);
  for(const auto& t : on_surface.mesh.cells)
    v_surface += CGAL::volume(on_surface.mesh.points[t[0]], on_surface.mesh.points[t[1]],
                              on_surface.mesh.points[t[2]], on_surface.mesh.points[t[3]]);
  RecordProperty("space_from_image_volume_error", std::to_string(v_direct / m.reference_volume - 1));
  RecordProperty("space_on_surface_volume_error", std::to_string(v_surface / m.reference_volume - 1));
  EXPECT_NEAR(v_surface, m.reference_volume, 0.02 * m.reference_volume); // it fits the surface's volume
  EXPECT_NEAR(v_direct, m.reference_volume, 0.05 * m.reference_volume);  // no volume fit without a surface
}

// The skull at 3.3: thin plates whose two sheets come within a fraction of a
// voxel, where remeshing makes the surface cross itself; the marching
// triangles there are kept, the rest is remeshed, and the user is told.
TEST(ImageIsoSurface, ThinPartsKeepTheirMarchingTriangles)
{
  const std::string path = RD_DATA_DIR "/images/skull_2.9.inr";
  if(!fs::exists(path))
    GTEST_SKIP() << path << " is missing (install libcgal-demo)";
  const Voxel_image_3 im = read_image(path);
  Image_segmentation_report r;
  const Surface_mesh_3 sm = rd_test::segment_image(im, threshold_options(3.3), &r);
  EXPECT_GT(r.iso.edge_length, 0); // a remeshing was kept
  EXPECT_GT(r.iso.kept_faces, 0u);
  EXPECT_LT(r.iso.kept_faces, num_faces(sm) / 4);
  EXPECT_TRUE(CGAL::is_closed(sm));
  EXPECT_FALSE(PMP::does_self_intersect(sm));
  EXPECT_LT(r.iso.max_vertex_distance, 0.05); // the kept marching vertices: within 1% of an edge
  bool told = false;
  for(const std::string& n : r.notices)
    told |= n.find("marching triangles near thin parts are kept") != std::string::npos;
  EXPECT_TRUE(told);
}

// An organ of four voxels (as in CGAL's 420.inr): thinner than the
// balloon's smoothing everywhere, so the balloon refuses it by name, auto
// takes the iso-surface, and that surface (its one component, under the
// speck size, is kept: it is the organ) meshes.
TEST(ImageIsoSurface, TinyOrganFallsToMarching)
{
  const Voxel_image_3 im = box_image("'tiny'", {{6, 6, 6}}, {{1, 1, 1}}, {{2, 2, 2}}, {{3, 3, 2}}, 4);
  std::string msg;
  Image_segmentation_options o = label_options(4);
  EXPECT_EQ(error_kind([&] { rd_test::segment_image(im, o); }, &msg), Input_error_kind::invalid_parameter);
  EXPECT_NE(msg.find("thinner than the balloon's smoothing"), std::string::npos) << msg;
  EXPECT_NE(msg.find("--segmentation marching"), std::string::npos) << msg;
  o.method = "auto";
  Image_segmentation_report r;
  const Surface_mesh_3 sm = rd_test::segment_image(im, o, &r);
  EXPECT_EQ(r.method, "marching");
  EXPECT_EQ(r.iso.dropped_components, 0u);
  EXPECT_TRUE(CGAL::is_closed(sm));
  EXPECT_EQ(euler_of(sm), 2);
  Space_disassembling_options so;
  so.granularity = 5;
  const Mesh_result_3<> result = space_disassembling_mesh_3(sm, so);
  ASSERT_EQ(result.status, Mesh_status::success);
  EXPECT_TRUE(check_validity(result.mesh).is_valid());
}
