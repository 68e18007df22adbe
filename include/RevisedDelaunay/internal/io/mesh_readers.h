// Readers of tet meshes: Medit (.mesh), VTK XML UnstructuredGrid (.vtu:
// ASCII, inline binary raw or zlib, appended raw or base64) and Gmsh
// (.msh 2.2 and 4.1, ASCII). Each yields the points and the tets; other
// cells are skipped.
#ifndef REVISED_DELAUNAY_INTERNAL_IO_MESH_READERS_H
#define REVISED_DELAUNAY_INTERNAL_IO_MESH_READERS_H

#include <RevisedDelaunay/Errors.h>
#include <RevisedDelaunay/Tetrahedral_mesh_3.h>

#ifdef REVISED_DELAUNAY_HAS_ZLIB
#include <zlib.h>
#endif

#include <array>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <unordered_map>
#include <vector>

namespace RevisedDelaunay {
namespace internal {

/// A tet soup as read: points and 0-based tets.
struct Tet_soup
{
  std::vector<std::array<double, 3>> points;
  std::vector<std::array<std::int64_t, 4>> tets;
};

[[noreturn]] inline void unreadable(const std::string& path, const std::string& what)
{
  throw Input_error(Input_error_kind::unreadable_file, path + ": " + what);
}

inline std::string read_whole_file(const std::string& path)
{
  std::ifstream in(path, std::ios::binary);
  if(!in)
    throw Input_error(Input_error_kind::missing_file, path + ": cannot open the file");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// --- Medit -----------------------------------------------------------------

inline Tet_soup read_medit_soup(const std::string& path)
{
  std::ifstream in(path);
  if(!in)
    throw Input_error(Input_error_kind::missing_file, path + ": cannot open the file");
  // Numbers per entry of the sections a 3D Medit file may hold.
  const std::map<std::string, int> width{{"Vertices", 4},       {"Edges", 3},       {"Triangles", 4},
                                         {"Quadrilaterals", 5}, {"Tetrahedra", 5},  {"Hexahedra", 9},
                                         {"Prisms", 7},         {"Corners", 1},     {"Ridges", 1},
                                         {"RequiredVertices", 1}, {"RequiredEdges", 1}, {"Normals", 3},
                                         {"Tangents", 3},       {"NormalAtVertices", 2}, {"TangentAtEdges", 3}};
  Tet_soup s;
  std::string word;
  bool dimension_seen = false;
  while(in >> word)
  {
    if(word[0] == '#')
    {
      std::getline(in, word);
      continue;
    }
    if(word == "MeshVersionFormatted")
    {
      int v;
      if(!(in >> v))
        unreadable(path, "no version after MeshVersionFormatted");
      continue;
    }
    if(word == "Dimension")
    {
      int d;
      if(!(in >> d) || d != 3)
        unreadable(path, "only Dimension 3 is supported");
      dimension_seen = true;
      continue;
    }
    if(word == "End")
      break;
    const auto w = width.find(word);
    if(w == width.end())
      unreadable(path, "unknown Medit keyword '" + word + "'");
    std::size_t count;
    if(!(in >> count))
      unreadable(path, "no count after " + word);
    if(word == "Vertices")
    {
      s.points.resize(count);
      for(auto& p : s.points)
      {
        double ref;
        if(!(in >> p[0] >> p[1] >> p[2] >> ref))
          unreadable(path, "truncated Vertices section");
      }
    }
    else if(word == "Tetrahedra")
    {
      s.tets.resize(count);
      for(auto& t : s.tets)
      {
        std::int64_t ref;
        if(!(in >> t[0] >> t[1] >> t[2] >> t[3] >> ref))
          unreadable(path, "truncated Tetrahedra section");
        for(auto& v : t)
          --v; // 1-based
      }
    }
    else
      for(std::size_t k = 0; k < count * std::size_t(w->second); ++k)
        if(!(in >> word))
          unreadable(path, "truncated section");
  }
  if(!dimension_seen && s.points.empty())
    unreadable(path, "not a Medit mesh (no Dimension, no Vertices)");
  return s;
}

// --- VTU -------------------------------------------------------------------

inline std::vector<unsigned char> base64_decode(const char* first, const char* last)
{
  auto value = [](char c) -> int {
    if(c >= 'A' && c <= 'Z')
      return c - 'A';
    if(c >= 'a' && c <= 'z')
      return c - 'a' + 26;
    if(c >= '0' && c <= '9')
      return c - '0' + 52;
    if(c == '+')
      return 62;
    if(c == '/')
      return 63;
    return -1;
  };
  std::vector<unsigned char> out;
  unsigned buffer = 0;
  int bits = 0;
  for(const char* c = first; c != last; ++c)
  {
    if(*c == '=')
    {
      bits = 0; // padding ends a group: a new one may follow (VTK encodes the header apart)
      buffer = 0;
      continue;
    }
    const int v = value(*c);
    if(v < 0)
      continue; // white space
    buffer = (buffer << 6) | unsigned(v);
    bits += 6;
    if(bits >= 8)
    {
      bits -= 8;
      out.push_back(static_cast<unsigned char>((buffer >> bits) & 0xFF));
    }
  }
  return out;
}

struct Xml_array
{
  std::string type, format;
  std::size_t components = 1;
  std::size_t offset = 0; // appended
  const char* first = nullptr;
  const char* last = nullptr;
};

inline std::string xml_attribute(const std::string& tag, const std::string& name)
{
  const std::string key = " " + name + "=\"";
  const std::size_t at = tag.find(key);
  if(at == std::string::npos)
    return {};
  const std::size_t begin = at + key.size();
  return tag.substr(begin, tag.find('"', begin) - begin);
}

inline std::size_t type_size(const std::string& path, const std::string& t)
{
  if(t == "Float64" || t == "Int64" || t == "UInt64")
    return 8;
  if(t == "Float32" || t == "Int32" || t == "UInt32")
    return 4;
  if(t == "Int16" || t == "UInt16")
    return 2;
  if(t == "Int8" || t == "UInt8")
    return 1;
  unreadable(path, "unsupported VTU data type '" + t + "'");
}

inline double number_at(const unsigned char* p, const std::string& t)
{
  auto get = [p](auto v) {
    std::memcpy(&v, p, sizeof v);
    return double(v);
  };
  if(t == "Float64") return get(double());
  if(t == "Float32") return get(float());
  if(t == "Int64") return get(std::int64_t());
  if(t == "UInt64") return get(std::uint64_t());
  if(t == "Int32") return get(std::int32_t());
  if(t == "UInt32") return get(std::uint32_t());
  if(t == "Int16") return get(std::int16_t());
  if(t == "UInt16") return get(std::uint16_t());
  if(t == "Int8") return get(std::int8_t());
  return get(std::uint8_t());
}

/// The raw bytes of a binary block: a header of sizes (header_type), then
/// the data, whole or as zlib blocks.
inline std::vector<unsigned char> vtu_block(const std::string& path, const std::vector<unsigned char>& bytes,
                                            std::size_t& used, std::size_t header, bool compressed)
{
  auto word = [&](std::size_t at) -> std::uint64_t {
    if(at + header > bytes.size())
      unreadable(path, "truncated binary VTU data");
    if(header == 8)
    {
      std::uint64_t v;
      std::memcpy(&v, bytes.data() + at, 8);
      return v;
    }
    std::uint32_t v;
    std::memcpy(&v, bytes.data() + at, 4);
    return v;
  };
  std::vector<unsigned char> out;
  if(!compressed)
  {
    const std::uint64_t n = word(used);
    if(used + header + n > bytes.size())
      unreadable(path, "truncated binary VTU data");
    out.assign(bytes.begin() + std::ptrdiff_t(used + header), bytes.begin() + std::ptrdiff_t(used + header + n));
    used += header + n;
    return out;
  }
#ifdef REVISED_DELAUNAY_HAS_ZLIB
  const std::uint64_t blocks = word(used), block_size = word(used + header), last_size = word(used + 2 * header);
  std::size_t at = used + (3 + blocks) * header;
  for(std::uint64_t b = 0; b < blocks; ++b)
  {
    const std::uint64_t packed = word(used + (3 + b) * header);
    const std::uint64_t size = (b + 1 == blocks && last_size != 0) ? last_size : block_size;
    if(at + packed > bytes.size())
      unreadable(path, "truncated compressed VTU data");
    const std::size_t old = out.size();
    out.resize(old + size);
    uLongf length = uLongf(size);
    if(uncompress(out.data() + old, &length, bytes.data() + at, uLong(packed)) != Z_OK || length != size)
      unreadable(path, "corrupt zlib block in VTU data");
    at += packed;
  }
  used = at;
  return out;
#else
  (void)used;
  unreadable(path, "zlib-compressed VTU needs zlib (the library was built without it)");
#endif
}

inline std::vector<double> vtu_values(const std::string& path, const Xml_array& a, std::size_t header,
                                      bool compressed, const std::vector<unsigned char>& appended)
{
  std::vector<double> out;
  if(a.format == "ascii")
  {
    std::istringstream in(std::string(a.first, a.last));
    double v;
    while(in >> v)
      out.push_back(v);
    return out;
  }
  std::vector<unsigned char> raw;
  if(a.format == "binary")
  {
    // Either one base64 stream (header and data) or two (VTK encodes the
    // header apart): decoding by groups handles both.
    const std::vector<unsigned char> bytes = base64_decode(a.first, a.last);
    std::size_t used = 0;
    raw = vtu_block(path, bytes, used, header, compressed);
  }
  else if(a.format == "appended")
  {
    std::size_t used = a.offset;
    raw = vtu_block(path, appended, used, header, compressed);
  }
  else
    unreadable(path, "unknown DataArray format '" + a.format + "'");
  const std::size_t size = type_size(path, a.type);
  out.resize(raw.size() / size);
  for(std::size_t i = 0; i < out.size(); ++i)
    out[i] = number_at(raw.data() + i * size, a.type);
  return out;
}

inline Tet_soup read_vtu_soup(const std::string& path)
{
  const std::string text = read_whole_file(path);
  const std::size_t root = text.find("<VTKFile");
  if(root == std::string::npos || text.find("UnstructuredGrid", root) == std::string::npos)
    unreadable(path, "not a VTK XML UnstructuredGrid file");
  const std::string root_tag = text.substr(root, text.find('>', root) - root);
  if(xml_attribute(root_tag, "byte_order") == "BigEndian")
    unreadable(path, "big-endian VTU is not supported");
  const std::string header_type = xml_attribute(root_tag, "header_type");
  const std::size_t header = header_type == "UInt64" ? 8 : 4;
  const std::string compressor = xml_attribute(root_tag, "compressor");
  const bool compressed = !compressor.empty();
  if(compressed && compressor != "vtkZLibDataCompressor")
    unreadable(path, "unsupported VTU compressor '" + compressor + "'");
  // Appended data: raw after '_', or base64.
  std::vector<unsigned char> appended;
  const std::size_t app = text.find("<AppendedData");
  if(app != std::string::npos)
  {
    const std::string tag = text.substr(app, text.find('>', app) - app);
    const std::size_t underscore = text.find('_', text.find('>', app));
    const std::size_t end = text.rfind("</AppendedData>");
    if(underscore == std::string::npos || end == std::string::npos || end < underscore)
      unreadable(path, "malformed AppendedData");
    if(xml_attribute(tag, "encoding") == "base64")
      appended = base64_decode(text.data() + underscore + 1, text.data() + end);
    else
      appended.assign(text.begin() + std::ptrdiff_t(underscore + 1), text.begin() + std::ptrdiff_t(end));
  }
  const std::size_t body_end = app == std::string::npos ? text.size() : app;
  auto array_in = [&](const std::string& section, const std::string& name) {
    const std::size_t s = text.find("<" + section, root);
    if(s == std::string::npos || s > body_end)
      unreadable(path, "no <" + section + "> section");
    const std::size_t e = text.find("</" + section + ">", s);
    for(std::size_t at = text.find("<DataArray", s); at != std::string::npos && at < e;
        at = text.find("<DataArray", at + 1))
    {
      const std::size_t close = text.find('>', at);
      const std::string tag = text.substr(at, close - at);
      if(!name.empty() && xml_attribute(tag, "Name") != name)
        continue;
      Xml_array a;
      a.type = xml_attribute(tag, "type");
      a.format = xml_attribute(tag, "format");
      const std::string nc = xml_attribute(tag, "NumberOfComponents");
      a.components = nc.empty() ? 1 : std::stoul(nc);
      const std::string off = xml_attribute(tag, "offset");
      a.offset = off.empty() ? 0 : std::stoul(off);
      const bool empty_element = text[close - 1] == '/';
      a.first = text.data() + close + 1;
      a.last = empty_element ? a.first : text.data() + text.find("</DataArray>", close);
      return vtu_values(path, a, header, compressed, appended);
    }
    unreadable(path, "no DataArray " + (name.empty() ? std::string("in ") + section : name));
  };
  Tet_soup s;
  const std::vector<double> xyz = array_in("Points", "");
  if(xyz.size() % 3)
    unreadable(path, "the points do not have 3 components");
  s.points.resize(xyz.size() / 3);
  for(std::size_t i = 0; i < s.points.size(); ++i)
    s.points[i] = {xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]};
  const std::vector<double> connectivity = array_in("Cells", "connectivity");
  const std::vector<double> offsets = array_in("Cells", "offsets");
  const std::vector<double> types = array_in("Cells", "types");
  if(offsets.size() != types.size())
    unreadable(path, "offsets and types differ in length");
  std::size_t begin = 0;
  for(std::size_t c = 0; c < types.size(); ++c)
  {
    const std::size_t end = std::size_t(offsets[c]);
    if(end < begin || end > connectivity.size())
      unreadable(path, "cell " + std::to_string(c) + " has a bad offset");
    if(types[c] == 10) // VTK_TETRA
    {
      if(end - begin != 4)
        unreadable(path, "tetra " + std::to_string(c) + " does not have 4 points");
      s.tets.push_back({std::int64_t(connectivity[begin]), std::int64_t(connectivity[begin + 1]),
                        std::int64_t(connectivity[begin + 2]), std::int64_t(connectivity[begin + 3])});
    }
    begin = end;
  }
  return s;
}

// --- Gmsh ------------------------------------------------------------------

inline Tet_soup read_gmsh_soup(const std::string& path)
{
  std::ifstream in(path);
  if(!in)
    throw Input_error(Input_error_kind::missing_file, path + ": cannot open the file");
  std::string word;
  if(!(in >> word) || word != "$MeshFormat")
    unreadable(path, "not a Gmsh file (no $MeshFormat)");
  double version;
  int binary, size;
  if(!(in >> version >> binary >> size))
    unreadable(path, "bad $MeshFormat");
  if(binary != 0)
    unreadable(path, "binary .msh is not supported: write ASCII (gmsh -bin 0, meshio binary=False)");
  const bool v4 = version >= 4;
  if(!v4 && !(version >= 2 && version < 3))
    unreadable(path, "unsupported .msh version " + std::to_string(version) + " (2.2 and 4.1 are)");
  Tet_soup s;
  std::unordered_map<std::int64_t, std::int64_t> node_index;
  std::vector<std::array<std::int64_t, 4>> tagged; // node tags
  while(in >> word)
  {
    if(word == "$Nodes")
    {
      if(v4)
      {
        std::size_t blocks, nodes;
        std::int64_t lo, hi;
        if(!(in >> blocks >> nodes >> lo >> hi))
          unreadable(path, "bad $Nodes header");
        for(std::size_t b = 0; b < blocks; ++b)
        {
          int dim, tag, parametric;
          std::size_t count;
          if(!(in >> dim >> tag >> parametric >> count))
            unreadable(path, "bad node block");
          std::vector<std::int64_t> tags(count);
          for(auto& t : tags)
            if(!(in >> t))
              unreadable(path, "truncated node tags");
          for(std::int64_t t : tags)
          {
            std::array<double, 3> p;
            if(!(in >> p[0] >> p[1] >> p[2]))
              unreadable(path, "truncated node coordinates");
            for(int k = 0; k < parametric * dim; ++k)
            {
              double u;
              in >> u;
            }
            node_index[t] = std::int64_t(s.points.size());
            s.points.push_back(p);
          }
        }
      }
      else
      {
        std::size_t nodes;
        if(!(in >> nodes))
          unreadable(path, "bad $Nodes header");
        for(std::size_t i = 0; i < nodes; ++i)
        {
          std::int64_t t;
          std::array<double, 3> p;
          if(!(in >> t >> p[0] >> p[1] >> p[2]))
            unreadable(path, "truncated $Nodes");
          node_index[t] = std::int64_t(s.points.size());
          s.points.push_back(p);
        }
      }
    }
    else if(word == "$Elements")
    {
      // Nodes per element of the types a 3D mesh holds (Gmsh's numbering).
      const std::map<int, int> nodes_of{{1, 2}, {2, 3}, {3, 4}, {4, 4}, {5, 8}, {6, 6}, {7, 5}, {15, 1},
                                        {8, 3}, {9, 6}, {11, 10}};
      auto nodes_for = [&](int type) {
        const auto it = nodes_of.find(type);
        if(it == nodes_of.end())
          unreadable(path, "unsupported element type " + std::to_string(type));
        return it->second;
      };
      if(v4)
      {
        std::size_t blocks, count;
        std::int64_t lo, hi;
        if(!(in >> blocks >> count >> lo >> hi))
          unreadable(path, "bad $Elements header");
        for(std::size_t b = 0; b < blocks; ++b)
        {
          int dim, tag, type;
          std::size_t n;
          if(!(in >> dim >> tag >> type >> n))
            unreadable(path, "bad element block");
          const int k = nodes_for(type);
          for(std::size_t e = 0; e < n; ++e)
          {
            std::int64_t id, v[10];
            in >> id;
            for(int j = 0; j < k; ++j)
              in >> v[j];
            if(!in)
              unreadable(path, "truncated element block");
            if(type == 4)
              tagged.push_back({v[0], v[1], v[2], v[3]});
          }
        }
      }
      else
      {
        std::size_t count;
        if(!(in >> count))
          unreadable(path, "bad $Elements header");
        for(std::size_t e = 0; e < count; ++e)
        {
          std::int64_t id, v[10];
          int type, tags;
          if(!(in >> id >> type >> tags))
            unreadable(path, "truncated $Elements");
          for(int t = 0; t < tags; ++t)
          {
            std::int64_t x;
            in >> x;
          }
          const int k = nodes_for(type);
          for(int j = 0; j < k; ++j)
            in >> v[j];
          if(!in)
            unreadable(path, "truncated $Elements");
          if(type == 4)
            tagged.push_back({v[0], v[1], v[2], v[3]});
        }
      }
    }
    else if(!word.empty() && word[0] == '$' && word.compare(0, 4, "$End") != 0)
    {
      // A section this reader does not need: skip to its end.
      const std::string end = "$End" + word.substr(1);
      std::string line;
      while(in >> line && line != end)
        ;
    }
  }
  for(const auto& t : tagged)
  {
    std::array<std::int64_t, 4> c;
    for(int k = 0; k < 4; ++k)
    {
      const auto it = node_index.find(t[k]);
      if(it == node_index.end())
        unreadable(path, "a tetrahedron names node " + std::to_string(t[k]) + ", which is not in $Nodes");
      c[k] = it->second;
    }
    s.tets.push_back(c);
  }
  return s;
}

} // namespace internal
} // namespace RevisedDelaunay

#endif // REVISED_DELAUNAY_INTERNAL_IO_MESH_READERS_H
