// fuzz/fuzz_mesh.cpp's checks in the normal suite: the reader on the fuzz seeds
// (fuzz/seeds/mesh) and on every file the fuzzer found a problem with
// (fuzz/regressions/mesh/, one file per finding; docs/robustness.md lists them).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "fuzz_util.h"
#include "hfx/mesh/mesh_io.h"

namespace fs = std::filesystem;

namespace {

int run_dir(const fs::path& dir) {
  std::vector<fs::path> files;
  if (fs::is_directory(dir))
    for (const auto& e : fs::directory_iterator(dir))
      if (e.is_regular_file()) files.push_back(e.path());
  std::sort(files.begin(), files.end());
  for (const fs::path& f : files) {
    std::ifstream in(f, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    const std::string bytes = ss.str();
    try {
      hfx::fuzz::one_mesh(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size());
    } catch (const hfx::fuzz::CheckFailure& e) {
      ADD_FAILURE() << f.string() << ": " << e.what();
    }
  }
  return static_cast<int>(files.size());
}

}  // namespace

TEST(MeshFuzz, SeedsAndFindingsPassTheReadersChecks) {
  EXPECT_GE(run_dir(fs::path(HFX_SOURCE_DIR) / "fuzz" / "seeds" / "mesh"), 4);
  run_dir(fs::path(HFX_SOURCE_DIR) / "fuzz" / "regressions" / "mesh");
}

// Fuzz findings (the files as the fuzzer wrote them):
// * crash_ply_property_before_element.ply: the vertex element line is mangled into the
//   format line, so the properties come before any element; OpenMesh's reader read past the
//   end of its element list (a crash).
// * timeout_ply_format_version_not_a_number.ply: "format binary_little_endian ropv erty
//   float z"; timeout_ply_format_version_beyond_float.ply: a version of 130 digits.
//   OpenMesh's reader looped for ever on the version it could not read.
// The header check now rejects both before OpenMesh sees them.
std::string read_error(const std::string& path) {
  try {
    hfx::mesh::read_mesh(path);
  } catch (const hfx::mesh::MeshError& e) {
    return e.what();
  }
  return "(read)";
}

TEST(MeshFuzz, PlyHeadersThatCrashedOrHungOpenMeshAreClearErrors) {
  const std::string dir = std::string(HFX_SOURCE_DIR) + "/fuzz/regressions/mesh/";
  for (const char* name : {"crash_ply_property_before_element.ply", "timeout_ply_format_version_not_a_number.ply",
                           "timeout_ply_format_version_beyond_float.ply"}) {
    const std::string e = read_error(dir + name);
    EXPECT_NE(e.find("the format line must be 'format ascii|binary_little_endian|binary_big_endian 1.0'"),
              std::string::npos) << e;
    EXPECT_NE(e.find(dir + name), std::string::npos) << e;
  }
  // A property before any element, with a good format line; an element without a count.
  const std::string path = ::testing::TempDir() + "hfx_mesh_fuzz_header.ply";
  for (const auto& [header, why] : std::vector<std::pair<std::string, std::string>>{
           {"ply\nformat ascii 1.0\nproperty float x\nelement vertex 1\nend_header\n0\n",
            "line 3: a property before any 'element' line"},
           {"ply\nformat ascii 1.0\nelement vertex\nproperty float x\nend_header\n0\n",
            "line 3: an element needs a name and a count"},
           // Fuzz finding (timeout_ply_list_property_without_name.ply): OpenMesh looped for ever.
           {"ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nelement face 1\nproperty list uchar int\n"
            "end_header\n0\n0\n",
            "line 6: a property needs a name after its type"},
           {"ply\nformat ascii 1.0\nelement vertex 1\nproperty float\nend_header\n0\n",
            "line 4: a property needs a name after its type"},
           // Words after the name, a list with extra words, unknown types, a float count.
           {"ply\nformat ascii 1.0\nelement vertex 1\nproperty float x y\nend_header\n0\n",
            "line 4: words after the property's name 'x': 'y' (a property is 'property TYPE NAME' or "
            "'property list COUNT-TYPE ITEM-TYPE NAME')"},
           {"ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nelement face 1\n"
            "property list uchar int vertex_indices extra words\nend_header\n0\n0\n",
            "line 6: words after the property's name 'vertex_indices': 'extra words'"},
           {"ply\nformat ascii 1.0\nelement vertex 1\nproperty float3 x\nend_header\n0\n",
            "line 4: unknown property type 'float3' (a property is 'property TYPE NAME'"},
           {"ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nelement face 1\n"
            "property list uchar vec3 vertex_indices\nend_header\n0\n0\n",
            "line 6: a list property needs two known types"},
           {"ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nelement face 1\n"
            "property list float int vertex_indices\nend_header\n0\n0\n",
            "line 6: the count type of a list property must be an integer type, not 'float'"}}) {
    std::ofstream(path, std::ios::binary) << header;
    const std::string e = read_error(path);
    EXPECT_NE(e.find(why), std::string::npos) << e;
  }
  std::remove(path.c_str());
}

// Fuzz finding of CI's bounded run (oom_ply_property_line_with_trailing_words.ply): a binary
// PLY whose property line is "property float roperty list uchar uint element face
// vertex_indices"; OpenMesh's reader ran out of memory (2.8 GB) on it.
TEST(MeshFuzz, PlyPropertyLineWithWordsAfterItsNameIsAClearError) {
  const std::string found = std::string(HFX_SOURCE_DIR) + "/fuzz/regressions/mesh/oom_ply_property_line_with_trailing_words.ply";
  const std::string e = read_error(found);
  EXPECT_NE(e.find("cannot read '" + found + "' as a ply mesh: its header is cut or malformed (line 4: words after "
                   "the property's name 'roperty': 'list uchar uint element face vertex_indices'"),
            std::string::npos)
      << e;
  EXPECT_NE(e.find("repair or re-export the mesh"), std::string::npos) << e;
}

// Fuzz finding (crash_obj_face_without_usable_vertices.obj): an OBJ whose faces' vertex
// references OpenMesh could not use (a face of vertices not defined yet, "3\x7f1/1", "3\x02\x86")
// failed an assertion in its reader (!vhandles.empty()), aborting the process; faces are
// checked before OpenMesh reads them.
TEST(MeshFuzz, ObjFacesThatAbortedOpenMeshAreClearErrors) {
  // fuzz_mesh in CI: more 'vc' lines than vertices made OpenMesh write a colour past its
  // vertex array (ASan: heap-buffer-overflow in set_color).
  const std::string colours =
      std::string(HFX_SOURCE_DIR) + "/fuzz/regressions/mesh/crash_obj_vertex_colours_beyond_vertices.obj";
  EXPECT_NE(read_error(colours).find("' is malformed (line "), std::string::npos) << read_error(colours);
  const std::string found = std::string(HFX_SOURCE_DIR) + "/fuzz/regressions/mesh/crash_obj_face_without_usable_vertices.obj";
  const std::string e = read_error(found);
  // (Its first vertex line is mangled: refused there, before its faces are reached.)
  EXPECT_NE(e.find("' is malformed (line 1: a 'v' line needs three numbers (each within a float's range))"),
            std::string::npos)
      << e;
  EXPECT_NE(e.find(found), std::string::npos) << e;
  const std::string path = ::testing::TempDir() + "hfx_mesh_fuzz_faces.obj";
  for (const auto& [text, why] : std::vector<std::pair<std::string, std::string>>{
           {"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n", "line 4: the face refers to vertex 4 but only 3 are defined"},
           {"v 0 0 0\nv 1 0 0\nv 0 1 0\nf -4 -2 -1\n", "line 4: the face refers to vertex -4 but only 3"},
           {"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n", "line 4: '0' is not a vertex reference"},
           {"v 0 0 0\nf\n", "line 2: a face without vertices"},
           // Fuzz finding (crash_obj_face_index_beyond_long.obj): the check itself negated
           // strtol's LONG_MIN (undefined behaviour, UBSan).
           {"v 0 0 0\nf 1 1 -99999999999999999999999\n", "line 2: the face refers to vertex -9223372036854775808"}}) {
    std::ofstream(path, std::ios::binary) << text;
    const std::string err = read_error(path);
    EXPECT_NE(err.find(why), std::string::npos) << err;
  }
  std::ofstream(path, std::ios::binary) << "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1/1/1 -2//1 3/1\n";
  EXPECT_EQ(hfx::mesh::read_mesh(path).face_count(), 1u);
  std::remove(path.c_str());
}

// Fuzz finding of CI's bounded run (heap_overflow_obj_vertex_line_with_nul.obj): a
// 'v' line "v 11  0\0lvt ..." that the face check counted as a vertex (strtod stopped at the
// NUL) and OpenMesh dropped (its float extraction fails there). A face then named the vertex
// OpenMesh did not have, and OpenMesh wrote its colour past the vertex array (ASan:
// heap-buffer-overflow in set_color). The check now reads lines as OpenMesh does.
TEST(MeshFuzz, ObjVertexLinesOpenMeshWouldDropAreClearErrors) {
  const std::string found = std::string(HFX_SOURCE_DIR) + "/fuzz/regressions/mesh/heap_overflow_obj_vertex_line_with_nul.obj";
  const std::string e = read_error(found);
  EXPECT_NE(e.find("' is malformed (line 2: a NUL byte (an OBJ file is text: is this a binary file?))"),
            std::string::npos)
      << e;
  const std::string path = ::testing::TempDir() + "hfx_mesh_fuzz_dropped.obj";
  // Two vertices, the third from the case, then two vertex colours (OpenMesh appends them to the first one's) and a face of all three.
  const std::string head = "v 0 0 0 1 0 0\nv 1 0 0\n", tail = "vc 0 0 1\nvc 0 1 0\nf 1 2 3\n";
  for (const auto& [vertex, why] : std::vector<std::pair<std::string, std::string>>{
           // Beyond a float: the stream fails, so OpenMesh drops the vertex.
           {"v 0 1e999 0\n", "line 3: a 'v' line needs three numbers (each within a float's range)"},
           {"v nan 0 0\n", "line 3: a 'v' line needs three numbers"},
           {std::string("v 0 1\0 0\n", 10), "line 3: a NUL byte"},
           // OpenMesh skips a line that starts with white space it does not trim.
           {"\vv 0 1 0\n", "line 6: the face refers to vertex 3 but only 2 are defined before it"}}) {
    std::ofstream(path, std::ios::binary) << head << vertex << tail;
    const std::string err = read_error(path);
    EXPECT_NE(err.find(why), std::string::npos) << err;
  }
  // A number followed by letters is what OpenMesh reads too ("3abc" is 3): accepted, the
  // vertex read, and the colours of the 'v' line and the 'vc' lines kept.
  std::ofstream(path, std::ios::binary) << head << "v 0 1 3abc\n" << tail;
  hfx::mesh::ReadInfo info;
  const hfx::mesh::Mesh m = hfx::mesh::read_mesh(path, &info);
  ASSERT_EQ(m.points.size(), 3u);
  EXPECT_EQ(m.points[2][2], 3.0f);
  EXPECT_TRUE(info.had_colors);
  std::remove(path.c_str());
}
