// mesh_io.h over OpenMesh 9. OpenMesh's readers report problems on its global error stream
// (omerr) and still return true; that stream is captured during a read so that a file with
// bad faces becomes an error instead of a silently smaller mesh.
#include "hfx/mesh/mesh_io.h"

#include <OpenMesh/Core/IO/MeshIO.hh>
#include <OpenMesh/Core/Mesh/PolyMesh_ArrayKernelT.hh>
#include <algorithm>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iostream>
#include <mutex>
#include <set>
#include <sstream>

#include "hfx/atomic_file.h"

namespace hfx::mesh {

namespace {

struct Traits : OpenMesh::DefaultTraits {
  typedef OpenMesh::Vec4f Color;  // float RGBA (OpenMesh's uchar/float PLY colours both map to it)
};
using OMesh = OpenMesh::PolyMesh_ArrayKernelT<Traits>;

std::string lower_extension(const std::string& path) {
  size_t slash = path.find_last_of('/');
  size_t dot = path.find_last_of('.');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return "";
  std::string ext = path.substr(dot);
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext;
}

const char* extension_of(MeshFormat f) {
  switch (f) {
    case MeshFormat::Ply:
      return ".ply";
    case MeshFormat::Obj:
      return ".obj";
    case MeshFormat::Off:
      return ".off";
    case MeshFormat::Stl:
      return ".stl";
  }
  return "";
}

// OpenMesh's omerr and omlog are process-wide: one read at a time redirects them.
std::mutex g_stream_mutex;

// OpenMesh's complaints as a user can act on them: its readers print counts glued to the
// text ("1The reader encountered invalid faces, ...") and name their own classes.
std::string in_our_words(std::string line) {
  size_t digits = 0;
  while (digits < line.size() && std::isdigit(static_cast<unsigned char>(line[digits]))) ++digits;
  if (digits > 0 && digits < line.size() && std::isupper(static_cast<unsigned char>(line[digits]))) line.erase(0, digits);
  while (!line.empty() && (line.back() == '.' || std::isspace(static_cast<unsigned char>(line.back())))) line.pop_back();
  if (line.rfind("The reader encountered invalid faces", 0) == 0)
    return "some faces cannot be read (a face refers to a vertex the file does not have, repeats a vertex or has "
           "fewer than three corners)";
  if (line.rfind("ImporterT: Face contains invalid vertex index", 0) == 0)
    return "a face refers to a vertex the file does not have";
  return line;
}

class CapturedErrors {
 public:
  CapturedErrors() : lock_(g_stream_mutex) {
    ::omerr().disconnect(std::cerr);
    ::omerr().connect(text_);
    ::omlog().disable();
  }
  ~CapturedErrors() {
    ::omerr().flush();
    ::omerr().disconnect(text_);
    ::omerr().connect(std::cerr);
    ::omlog().enable();
  }
  // What OpenMesh complained about, one message per line, without the notes about faces
  // its importer kept by copying vertices (counted in `recovered`).
  std::string text(long* recovered) {
    ::omerr().flush();
    std::istringstream lines(text_.str());
    std::string line, out;
    long kept = 0;
    std::set<std::string> said;
    while (std::getline(lines, line)) {
      if (line.empty()) continue;
      if (line.rfind("PolyMeshT::add_face:", 0) == 0) {  // complex edge/vertex: re-added with copies
        ++kept;
        continue;
      }
      line = in_our_words(line);
      if (said.insert(line).second) out += (out.empty() ? "" : "; ") + line;
    }
    if (recovered) *recovered = kept;
    return out;
  }

 private:
  std::lock_guard<std::mutex> lock_;
  std::ostringstream text_;
};

float finite_or_zero(float v) { return std::isfinite(v) ? v : 0.0f; }

}  // namespace

MeshFormat format_of(const std::string& path, bool for_writing) {
  std::string ext = lower_extension(path);
  if (ext == ".ply") return MeshFormat::Ply;
  if (ext == ".obj") return MeshFormat::Obj;
  if (!for_writing && ext == ".off") return MeshFormat::Off;
  if (!for_writing && ext == ".stl") return MeshFormat::Stl;
  if (for_writing && (ext == ".off" || ext == ".stl"))
    throw MeshError("'" + path + "': hfx writes meshes with vertex colours as .ply (binary) or .obj, not " + ext);
  std::string what = ext.empty() ? "has no extension" : "has the unknown extension '" + ext + "'";
  if (for_writing)
    throw MeshError("'" + path + "' " + what + "; write a mesh as .ply (binary, vertex colours) or .obj");
  throw MeshError("'" + path + "' " + what + "; hfx reads meshes from .ply, .obj, .off and .stl files");
}

namespace {

// OpenMesh's PLY reader loops for ever on some cut headers (a property line cut within its
// type): the header is checked here first. It must start with "ply", end with "end_header"
// within 64 KB, and have only the keywords and property types of the PLY format; the format
// line names a known format and version 1.0 (OpenMesh loops for ever on a version it cannot
// read), and every property is 'property TYPE NAME' or 'property list COUNT-TYPE ITEM-TYPE
// NAME', nothing after the name, following an element line with a name and a count
// (OpenMesh reads past the end of its element list on a property before any element, and
// runs out of memory on a property line with words after its name).
void check_ply_header(const std::string& path, std::istream& in) {
  // Every element takes at least a byte of the file: a header declaring more elements than
  // the file has bytes is malformed (OpenMesh would reserve memory for all of them first).
  in.seekg(0, std::ios::end);
  const std::streamoff file_bytes = in.tellg();
  in.clear();
  in.seekg(0);
  double declared = 0;
  std::string head(65536, '\0');
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  head.resize(static_cast<size_t>(in.gcount()));
  in.clear();
  in.seekg(0);
  auto bad = [&](int line, const std::string& why) {
    throw MeshError("cannot read '" + path + "' as a ply mesh: its header is cut or malformed" +
                    (line > 0 ? " (line " + std::to_string(line) + ": " + why + ")" : " (" + why + ")") +
                    "; repair or re-export the mesh");
  };
  static const char* const types[] = {"char",  "uchar",  "short", "ushort", "int",    "uint",  "float",
                                      "double", "int8",  "uint8", "int16",  "uint16", "int32", "uint32",
                                      "float32", "float64"};
  auto known = [&](const std::string& t) {
    for (const char* k : types)
      if (t == k) return true;
    return false;
  };
  std::istringstream lines(head);
  std::string line;
  bool element = false;
  for (int n = 1; std::getline(lines, line); ++n) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (lines.eof()) bad(n, "it ends before 'end_header'");
    std::istringstream words(line);
    std::string key;
    words >> key;
    if (n == 1) {
      if (key != "ply") bad(1, "a PLY file starts with 'ply'");
      continue;
    }
    if (key == "end_header") return;
    if (key == "comment" || key == "obj_info") continue;
    if (key == "format") {
      std::string name, version, rest;
      words >> name >> version >> rest;
      char* end = nullptr;
      // PLY has one version, 1.0 (OpenMesh loops for ever on one it cannot read as a float).
      const bool numeric = !version.empty() && std::strtod(version.c_str(), &end) == 1.0 && *end == '\0';
      if ((name != "ascii" && name != "binary_little_endian" && name != "binary_big_endian") || !numeric ||
          !rest.empty())
        bad(n, "the format line must be 'format ascii|binary_little_endian|binary_big_endian 1.0'");
      continue;
    }
    if (key == "element") {
      std::string name, count;
      words >> name >> count;
      if (name.empty() || count.empty() || count.find_first_not_of("0123456789") != std::string::npos)
        bad(n, "an element needs a name and a count");
      declared += std::strtod(count.c_str(), nullptr);
      if (file_bytes >= 0 && declared > static_cast<double>(file_bytes))
        bad(n, "the header declares " + count + " '" + name + "' elements, more than the file's " +
                   std::to_string(file_bytes) + " bytes can hold");
      element = true;
      continue;
    }
    if (key != "property") bad(n, "unknown keyword '" + key + "'");
    if (!element) bad(n, "a property before any 'element' line");
    const char* const form = " (a property is 'property TYPE NAME' or 'property list COUNT-TYPE ITEM-TYPE NAME')";
    std::string type, count_type, item_type;
    words >> type;
    const bool list = type == "list";
    if (list) {
      words >> count_type >> item_type;
      if (!known(count_type) || !known(item_type)) bad(n, "a list property needs two known types" + std::string(form));
      if (count_type.find("float") != std::string::npos || count_type == "double")
        bad(n, "the count type of a list property must be an integer type, not '" + count_type + "'");
    } else if (!known(type)) {
      bad(n, "unknown property type '" + type + "'" + form);
    }
    std::string name;  // OpenMesh loops for ever on a property without one
    if (!(words >> name)) bad(n, "a property needs a name after its type");
    // OpenMesh reads such a line as some other property and then runs out of memory.
    std::string extra, rest;
    if (words >> extra) {
      std::getline(words, rest);
      bad(n, "words after the property's name '" + name + "': '" + extra + rest + "'" + form);
    }
  }
  bad(0, head.size() == 65536 ? "no 'end_header' in its first 64 KB" : "it ends before 'end_header'");
}

// OpenMesh's OBJ reader asserts (aborting the process) on a face none of whose vertices it
// can use, and writes a vertex colour at any index below its colour count, vertex or not:
// every vertex reference of an `f` line is checked here first. It must be a non-zero
// integer (negative: relative to the vertices so far), optionally followed by /texture and
// /normal indices, and name a vertex defined before the face. Lines are read as OpenMesh
// reads them (trimmed of " \t\r\n", skipped when they then start with '#' or other
// white space, numbers extracted as floats by a stream), so that every `v` line accepted
// here is one vertex there: a `v` line OpenMesh would drop is an error, not a shifted count.
void check_obj_faces(const std::string& path, std::istream& in) {
  std::string line;
  long vertices = 0, vertex_colours = 0;
  for (long n = 1; std::getline(in, line); ++n) {
    auto bad = [&](const std::string& why) {
      throw MeshError("'" + path + "' is malformed (line " + std::to_string(n) + ": " + why +
                      "); repair or re-export the mesh");
    };
    if (line.find('\0') != std::string::npos) bad("a NUL byte (an OBJ file is text: is this a binary file?)");
    const size_t first = line.find_first_not_of(" \t\r\n");
    if (first == std::string::npos || line[first] == '#' ||
        std::isspace(static_cast<unsigned char>(line[first])))
      continue;
    std::istringstream words(line.substr(first, line.find_last_not_of(" \t\r\n") + 1 - first));
    std::string key;
    words >> key;
    // A vertex (or vertex colour) line whose first three words OpenMesh does not read as
    // numbers is one it skips: the vertex count, and with it every later check, would be wrong.
    auto three_numbers = [&] {
      float number;
      for (int k = 0; k < 3; ++k)
        if (!(words >> number)) bad("a '" + key + "' line needs three numbers (each within a float's range)");
    };
    if (key == "v") {
      three_numbers();
      ++vertices;
    }
    if (key == "vc") {  // the colour of the next vertex without one: it must exist
      three_numbers();
      if (++vertex_colours > vertices)
        bad("a vertex colour ('vc') for vertex " + std::to_string(vertex_colours) + " but only " +
            std::to_string(vertices) + " are defined before it");
    }
    if (key != "f") continue;
    std::string ref;
    int count = 0;
    while (words >> ref) {
      const std::string index = ref.substr(0, ref.find('/'));
      char* end = nullptr;
      const long v = std::strtol(index.c_str(), &end, 10);
      if (index.empty() || *end != '\0' || v == 0)
        bad("'" + ref + "' is not a vertex reference (a face lists vertex numbers from 1, or negative ones)");
      if (v > vertices || v < -vertices)  // (not -v: strtol gives LONG_MIN for a huge negative one)
        bad("the face refers to vertex " + std::to_string(v) + " but only " + std::to_string(vertices) +
            " are defined before it");
      ++count;
    }
    if (count == 0) bad("a face without vertices");
  }
  in.clear();
  in.seekg(0);
}

}  // namespace

Mesh read_mesh(const std::string& path, ReadInfo* info) {
  MeshFormat format = format_of(path, false);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw MeshError("cannot read '" + path + "': " + std::strerror(errno));
  if (format == MeshFormat::Ply) check_ply_header(path, in);
  if (format == MeshFormat::Obj) check_obj_faces(path, in);
  OMesh om;
  om.request_vertex_colors();
  OpenMesh::IO::Options options = OpenMesh::IO::Options::VertexColor;
  bool ok;
  std::string complaints;
  long recovered = 0;
  {
    CapturedErrors errors;
    try {
      // STL by name: OpenMesh tells ASCII from binary STL by the file's size.
      ok = format == MeshFormat::Stl ? OpenMesh::IO::read_mesh(om, path, options)
                                     : OpenMesh::IO::read_mesh(om, in, extension_of(format), options);
    } catch (const std::bad_alloc&) {
      throw MeshError("cannot read '" + path + "': out of memory (does its header claim more elements than it holds?)");
    }
    complaints = errors.text(&recovered);
  }
  if (!ok) {
    throw MeshError("cannot read '" + path + "' as a " + std::string(extension_of(format) + 1) + " mesh" +
                    (complaints.empty() ? std::string(" (not a valid file of that format?)") : ": " + complaints));
  }
  if (!complaints.empty())
    throw MeshError("'" + path + "' is malformed: " + complaints + "; repair or re-export the mesh");
  if (om.n_vertices() == 0) throw MeshError("'" + path + "' holds no vertices (an empty file, or not a mesh?)");

  Mesh mesh;
  mesh.points.reserve(om.n_vertices());
  for (auto v : om.vertices()) {
    const auto& p = om.point(v);
    if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2]))
      throw MeshError("'" + path + "': vertex " + std::to_string(v.idx()) + " has a non-finite coordinate");
    mesh.points.push_back({p[0], p[1], p[2]});
  }
  mesh.face_vertices.reserve(om.n_faces() * 4);
  mesh.face_starts.reserve(om.n_faces() + 1);
  for (auto f : om.faces()) {
    for (auto v : om.fv_range(f)) mesh.face_vertices.push_back(static_cast<uint32_t>(v.idx()));
    mesh.face_starts.push_back(static_cast<uint32_t>(mesh.face_vertices.size()));
  }
  // STL has no colours (OpenMesh leaves the option as it was asked for).
  bool colors = format != MeshFormat::Stl && options.check(OpenMesh::IO::Options::VertexColor);
  if (colors) {
    mesh.set_color_channels(3);
    for (auto v : om.vertices()) {
      const auto& c = om.color(v);
      for (int k = 0; k < 3; ++k) mesh.colors[static_cast<size_t>(v.idx()) * 3 + k] = finite_or_zero(c[k]);
    }
  }
  if (info) {
    info->had_colors = colors;
    info->split_faces = recovered;
  }
  return mesh;
}

namespace {

void check_mesh(const std::string& path, const Mesh& mesh) {
  if (mesh.points.empty()) throw MeshError("nothing to write to '" + path + "': the mesh has no vertices");
  if (mesh.color_channels != 0 && mesh.color_channels != 3 && mesh.color_channels != 4)
    throw MeshError("internal: a mesh with " + std::to_string(mesh.color_channels) + " colour channels");
  if (mesh.colors.size() != mesh.points.size() * static_cast<size_t>(mesh.color_channels))
    throw MeshError("internal: the mesh's colour array does not match its vertex count");
  for (uint32_t v : mesh.face_vertices)
    if (v >= mesh.points.size())
      throw MeshError("internal: a face refers to vertex " + std::to_string(v) + " of " +
                      std::to_string(mesh.points.size()));
}

// Throws Cancelled when the write's cancel flag is set (checked every 64k elements).
void check_cancel(const WriteOptions& options, size_t i) {
  if ((i & 0xffff) == 0 && options.cancel && options.cancel->load(std::memory_order_relaxed)) throw Cancelled();
}

void write_ply(std::ostream& out, const Mesh& mesh, const WriteOptions& options) {
  OMesh om;
  const int channels = mesh.color_channels;
  if (channels) om.request_vertex_colors();
  om.reserve(mesh.points.size(), mesh.face_vertices.size(), mesh.face_count());
  const bool uchar = options.color_type == ColorType::UChar;
  auto color_of = [&](size_t v) {
    OMesh::Color c(0, 0, 0, 1);
    for (int k = 0; k < channels; ++k) {
      float x = finite_or_zero(mesh.colors[v * channels + k]);
      // Bytes are round(clamp(x) * 255), computed here (OpenMesh neither clamps nor rounds in
      // double); k/255 then converts back to exactly k in OpenMesh's writer.
      c[k] = uchar ? static_cast<float>(std::lround(std::clamp(double(x), 0.0, 1.0) * 255.0)) / 255.0f : x;
    }
    return c;
  };
  for (size_t v = 0; v < mesh.points.size(); ++v) {
    check_cancel(options, v);
    const auto& p = mesh.points[v];
    auto h = om.add_vertex(OMesh::Point(p[0], p[1], p[2]));
    if (channels) om.set_color(h, color_of(v));
  }
  std::vector<OMesh::VertexHandle> corners;
  for (size_t f = 0; f < mesh.face_count(); ++f) {
    check_cancel(options, f);
    corners.clear();
    for (uint32_t v : mesh.face(f)) corners.push_back(OMesh::VertexHandle(static_cast<int>(v)));
    if (om.add_face(corners).is_valid()) continue;
    // A face the half-edge structure cannot hold (a non-manifold edge or vertex, a repeated
    // corner) is kept with copies of its vertices, as OpenMesh's own readers do.
    for (auto& c : corners) {
      auto copy = om.add_vertex(om.point(c));
      if (channels) om.set_color(copy, om.color(c));
      c = copy;
    }
    om.add_face(corners);
  }
  OpenMesh::IO::Options opt = OpenMesh::IO::Options::Binary;
  if (channels) opt += OpenMesh::IO::Options::VertexColor;
  if (channels == 4) opt += OpenMesh::IO::Options::ColorAlpha;
  if (channels && !uchar) opt += OpenMesh::IO::Options::ColorFloat;
  bool ok;
  std::string complaints;
  {
    CapturedErrors errors;
    ok = OpenMesh::IO::write_mesh(om, out, ".ply", opt);
    complaints = errors.text(nullptr);
  }
  if (!ok) throw MeshError("the PLY writer failed" + (complaints.empty() ? std::string() : ": " + complaints));
}

// OBJ by hand: OpenMesh's OBJ writer has no vertex colours, and the format is one line per
// element. Colours use the `v x y z r g b` extension (no alpha there), clamped to 0..1
// unless float colours were asked for, as in PLY.
void write_obj(std::ostream& out, const Mesh& mesh, const WriteOptions& options) {
  const bool clamp = options.color_type == ColorType::UChar;
  out << "# written by hfx: " << mesh.points.size() << " vertices, " << mesh.face_count() << " faces"
      << (mesh.color_channels ? ", vertex colours as 'v x y z r g b'" : "") << "\n";
  char line[160];
  auto put = [&](char*& p, float x) {
    *p++ = ' ';
    p = std::to_chars(p, line + sizeof line, finite_or_zero(x)).ptr;  // shortest round-trip form
  };
  for (size_t v = 0; v < mesh.points.size(); ++v) {
    check_cancel(options, v);
    char* p = line;
    *p++ = 'v';
    for (float x : mesh.points[v]) put(p, x);
    for (int k = 0; k < std::min(mesh.color_channels, 3); ++k) {
      float c = mesh.colors[v * mesh.color_channels + k];
      put(p, clamp ? std::clamp(finite_or_zero(c), 0.0f, 1.0f) : c);
    }
    *p++ = '\n';
    out.write(line, p - line);
  }
  for (size_t f = 0; f < mesh.face_count(); ++f) {
    check_cancel(options, f);
    out << 'f';
    for (uint32_t v : mesh.face(f)) out << ' ' << (v + 1);
    out << '\n';
  }
}

}  // namespace

uint64_t estimated_file_bytes(const std::string& path, const Mesh& mesh, const WriteOptions& options) {
  const uint64_t vertices = mesh.points.size(), faces = mesh.face_count(), corners = mesh.face_vertices.size();
  const uint64_t channels = static_cast<uint64_t>(mesh.color_channels);
  if (format_of(path, true) == MeshFormat::Ply) {
    const uint64_t colour = channels * (options.color_type == ColorType::UChar ? 1 : 4);
    return 512 + vertices * (12 + colour) + faces + corners * 4;
  }
  // "v" and up to six shortest round-trip floats (at most 15 characters and a space each);
  // "f" and up to ten digits and a space per corner.
  return 128 + vertices * (2 + (3 + std::min<uint64_t>(channels, 3)) * 16) + faces * 2 + corners * 11;
}

void write_mesh(const std::string& path, const Mesh& mesh, const WriteOptions& options) {
  MeshFormat format = format_of(path, true);
  check_mesh(path, mesh);
  try {
    if (options.space_check)
      check_free_space(path, estimated_file_bytes(path, mesh, options),
                       "--no-space-check writes anyway; a full disk is still an error");
    AtomicFile file(path);
    file.cancel_on(options.cancel);
    try {
      if (format == MeshFormat::Ply)
        write_ply(file.stream(), mesh, options);
      else
        write_obj(file.stream(), mesh, options);
    } catch (const MeshError& e) {
      // A full disk shows first as the stream's error; then the writer's complaint.
      const std::string why = file.failure();
      throw MeshError(why.empty() ? "cannot write '" + path + "': " + e.what() : why);
    }
    if (options.cancel && options.cancel->load(std::memory_order_relaxed)) throw Cancelled();
    file.commit();
  } catch (const FileError& e) {
    throw MeshError(e.what());
  }
}

}  // namespace hfx::mesh
