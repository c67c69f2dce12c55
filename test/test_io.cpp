// Reading and writing: round trips, the shared assignment files, malformed input.
#include <mlsurf/error.h>
#include <mlsurf/internal/unfinished_outputs.h>
#include <mlsurf/io.h>

#include "test_support.h"

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>

#include <atomic>
#include <csignal>
#include <thread>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

using namespace mlsurf;
using mlsurf::test::temp_dir;
using mlsurf::test::write_temp;

namespace {

Point_cloud random_cloud(std::size_t n, bool normals) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-3, 3);
  Point_cloud c;
  for (std::size_t i = 0; i < n; ++i) {
    c.points.emplace_back(u(rng), u(rng), u(rng));
    if (normals) {
      Vector v(u(rng), u(rng), u(rng) + 10);
      c.normals.push_back(v / std::sqrt(v.squared_length()));
    }
  }
  return c;
}

Triangle_mesh tetrahedron() {
  Triangle_mesh m;
  m.vertices = {Point(0, 0, 0), Point(1, 0, 0), Point(0, 1, 0), Point(0, 0, 1)};
  m.triangles = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  return m;
}

// Expects read_points(path) to throw an Error whose message holds `needle`.
void expect_read_error(const std::string& name, const std::string& content, const std::string& needle) {
  const std::string path = write_temp(name, content);
  try {
    read_points(path);
    ADD_FAILURE() << name << ": no error, expected one mentioning '" << needle << "'";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << name << ": " << e.what();
    EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << "the message names the file: " << e.what();
  }
}

std::string big_endian_ply() {
  std::string s = "ply\nformat binary_big_endian 1.0\nelement vertex 2\nproperty double x\nproperty double y\n"
                  "property double z\nproperty float nx\nproperty float ny\nproperty float nz\nend_header\n";
  auto put = [&](auto v) {
    char b[sizeof v];
    std::memcpy(b, &v, sizeof v);
    std::reverse(b, b + sizeof v);
    s.append(b, sizeof v);
  };
  for (int i = 0; i < 2; ++i) {
    put(double(i + 0.5)), put(double(-i)), put(double(2 * i));
    put(0.0f), put(0.0f), put(2.0f);
  }
  return s;
}

}  // namespace

TEST(Io, PointRoundTripThroughPly) {
  const Point_cloud c = random_cloud(200, true);
  std::vector<Rgb> colors(c.size(), Rgb{1, 2, 3});
  const std::string path = temp_dir() + "/points.ply";
  write_points(path, c.points, c.normals, colors);
  const Point_cloud back = read_points(path);
  ASSERT_EQ(back.size(), c.size());
  ASSERT_TRUE(back.has_valid_normals());
  for (std::size_t i = 0; i < c.size(); ++i) {
    EXPECT_NEAR(std::sqrt(CGAL::squared_distance(back.points[i], c.points[i])), 0, 1e-5);
    EXPECT_NEAR(back.normals[i] * c.normals[i], 1, 1e-6);
  }
}

TEST(Io, PointsRoundTripEveryFormat) {
  const Point_cloud c = random_cloud(200, true);
  for (std::string ext : {"ply", "xyz", "pts", "txt", "off", "XYZ"}) {
    const std::string path = temp_dir() + "/points." + ext;
    write_points(path, c.points, c.normals);
    const Point_cloud back = read_points(path);
    ASSERT_EQ(back.size(), c.size()) << path;
    ASSERT_TRUE(back.has_valid_normals()) << path;
    const double tolerance = ext == "ply" ? 1e-5 : 1e-12;  // float in binary PLY, 17 digits in text
    for (std::size_t i = 0; i < c.size(); ++i) {
      EXPECT_NEAR(std::sqrt(CGAL::squared_distance(back.points[i], c.points[i])), 0, tolerance) << path;
      EXPECT_NEAR(back.normals[i] * c.normals[i], 1, 1e-6) << path;
    }
  }
  const std::string without_normals = temp_dir() + "/bare.xyz";
  write_points(without_normals, c.points);
  EXPECT_FALSE(read_points(without_normals).has_normals());
}

TEST(Io, PointWriterRejectsWhatItCannotWrite) {
  const Point_cloud c = random_cloud(10, true);
  const std::string unknown = temp_dir() + "/points.las";
  EXPECT_FALSE(is_point_path(unknown));
  EXPECT_THROW(write_points(unknown, c.points, c.normals), Error);
  EXPECT_FALSE(std::filesystem::exists(unknown));
  const std::string coloured = temp_dir() + "/coloured.xyz";  // an xyz reader would take the colours for normals
  EXPECT_THROW(write_points(coloured, c.points, {}, std::vector<Rgb>(c.size(), Rgb{1, 2, 3})), Error);
  EXPECT_FALSE(std::filesystem::exists(coloured));
}

TEST(Io, MeshRoundTripEveryFormat) {
  Triangle_mesh m = tetrahedron();
  for (const Point& p : m.vertices) m.normals.push_back((p - CGAL::ORIGIN) + Vector(1, 1, 1));
  for (Vector& n : m.normals) n = n / std::sqrt(n.squared_length());
  for (std::string ext : {"off", "obj", "ply"})
    for (bool ascii : {false, true}) {
      const std::string path = temp_dir() + "/tet_" + std::to_string(ascii) + "." + ext;
      write_mesh(path, m, ascii);
      const Triangle_mesh back = read_mesh(path);
      EXPECT_EQ(back.vertices.size(), 4u) << path;
      EXPECT_EQ(back.triangles, m.triangles) << path;
      const Point_cloud points = read_points(path);
      ASSERT_TRUE(points.has_valid_normals()) << path;
      for (std::size_t i = 0; i < 4; ++i) EXPECT_NEAR(points.normals[i] * m.normals[i], 1, 1e-6) << path;
    }
}

TEST(Io, XyzWithAndWithoutNormals) {
  Point_cloud three = read_points(write_temp("a.xyz", "0 0 0\n1 2 3\n# comment\n4 5 6"));
  EXPECT_EQ(three.size(), 3u);
  EXPECT_FALSE(three.has_normals());
  Point_cloud six = read_points(write_temp("b.xyz", "0 0 0 0 0 2\r\n1 2 3 0 3 0\r\n"));
  ASSERT_EQ(six.size(), 2u);
  EXPECT_DOUBLE_EQ(six.normals[0].z(), 1.0);  // normalised on load
  EXPECT_DOUBLE_EQ(six.normals[1].y(), 1.0);
}

TEST(Io, OffVariants) {
  // Counts on the header line, comments, CRLF, no final newline, dummy face.
  Point_cloud a = read_points(write_temp("a.off", "NOFF 3 1 0\r\n# c\r\n0 0 0 0 0 1\r\n1 0 0 0 0 1\r\n0 1 0 0 0 1\r\n1 2 3"));
  EXPECT_EQ(a.size(), 3u);
  EXPECT_TRUE(a.has_valid_normals());
  Point_cloud b = read_points(write_temp("b.off", "OFF\n# counts on the next line\n3 0 0\n0 0 0\n1 0 0\n0 1 0\n"));
  EXPECT_EQ(b.size(), 3u);
  EXPECT_FALSE(b.has_normals());
  Point_cloud c = read_points(write_temp("c.off", "COFF\n2 0 0\n0 0 0 255 0 0 255\n1 1 1 0 255 0 255\n"));
  EXPECT_EQ(c.size(), 2u);
  EXPECT_FALSE(c.has_normals());
  Point_cloud d = read_points(write_temp("d.off", "CNOFF\n1 0 0\n1 2 3 0 3 4 1 1 1 1\n"));
  ASSERT_TRUE(d.has_valid_normals());
  EXPECT_DOUBLE_EQ(d.normals[0].y(), 0.6);
}

TEST(Io, BinaryBigEndianPlyWithDoubles) {
  const Point_cloud c = read_points(write_temp("be.ply", big_endian_ply()));
  ASSERT_EQ(c.size(), 2u);
  EXPECT_EQ(c.points[1], Point(1.5, -1, 2));
  EXPECT_DOUBLE_EQ(c.normals[1].z(), 1.0);
}

TEST(Io, AsciiPlyWithExtraPropertiesAndFaces) {
  const std::string ply =
      "ply\nformat ascii 1.0\ncomment x\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
      "property uchar red\nproperty float nx\nproperty float ny\nproperty float nz\n"
      "element face 1\nproperty list uchar int vertex_indices\nend_header\n"
      "0 0 0 9 1 0 0\n1 0 0 9 1 0 0\n0 1 0 9 0 0 0\n3 0 1 2\n";
  const Point_cloud c = read_points(write_temp("extra.ply", ply));
  ASSERT_EQ(c.size(), 3u);
  EXPECT_EQ(c.invalid_normals, 1u);  // the zero normal is counted, not silently kept
  EXPECT_EQ(c.normals[2], Vector(0, 0, 0));
  EXPECT_EQ(read_mesh(write_temp("extra2.ply", ply)).triangles.size(), 1u);
}

TEST(Io, InvalidNormalsAreCounted) {
  const Point_cloud c = read_points(write_temp("n.xyz", "0 0 0 0 0 0\n1 0 0 nan 0 1\n2 0 0 0 0 1\n"));
  EXPECT_EQ(c.invalid_normals, 2u);
  EXPECT_FALSE(c.has_valid_normals());
}

TEST(Io, ObjPairsByOrderAndReportsMismatch) {
  const Point_cloud c = read_points(write_temp("a.obj", "v 0 0 0\nvn 0 0 3\nv 1 0 0\nvn 0 2 0\nf 1 2 1\n"));
  ASSERT_EQ(c.size(), 2u);
  EXPECT_DOUBLE_EQ(c.normals[0].z(), 1.0);
  EXPECT_DOUBLE_EQ(c.normals[1].y(), 1.0);
  expect_read_error("mismatch.obj", "v 0 0 0\nv 1 0 0\nvn 0 0 1\n", "counts must match");
}

TEST(Io, ErrorsQuoteAFewPrintableCharactersOnly) {
  // A binary file read as text: the message shows a short, escaped excerpt.
  const std::string junk = std::string("OFF\n\x1b[2J\x07\x01\xff", 12) + std::string(200, 'z') + " 0 0\n";
  const std::string path = write_temp("junk.off", junk);
  try {
    read_points(path);
    ADD_FAILURE() << "no error for junk.off";
  } catch (const Error& e) {
    const std::string message = e.what();
    for (const char c : message) EXPECT_FALSE(static_cast<unsigned char>(c) < 0x20 || c == 0x7f) << message;
    EXPECT_NE(message.find("\\x1b[2J\\x07\\x01\\xff"), std::string::npos) << message;
    EXPECT_LT(message.size(), path.size() + 120) << message;
  }
}

TEST(Io, MalformedFilesGiveClearErrors) {
  expect_read_error("empty.off", "", "empty file");
  expect_read_error("header.off", "OFFX\n1 0 0\n0 0 0\n", "expected an OFF");
  expect_read_error("counts.off", "OFF\nthree 0 0\n", "counts");
  expect_read_error("truncated.off", "OFF\n3 0 0\n0 0 0\n1 1 1\n", "truncated");
  expect_read_error("truncated_faces.off", "OFF\n3 2 0\n0 0 0\n1 1 1\n2 2 2\n3 0 1 2\n", "faces");
  expect_read_error("short_vertex.off", "NOFF\n1 0 0\n0 0 0 1\n", "needs 6 numbers");
  expect_read_error("nan.off", "OFF\n2 0 0\n0 0 0\nnan 1 1\n", "NaN");
  expect_read_error("inf.xyz", "0 0 0\n1 inf 1\n", "NaN or infinite");
  expect_read_error("word.xyz", "0 0 0\n1 one 1\n", "'one' is not a number");
  expect_read_error("columns.xyz", "0 0 0\n1 1 1 0 0 1\n", "columns");
  expect_read_error("four.xyz", "0 0 0 1\n", "4 columns");
  expect_read_error("absurd.off", "OFF\n999999999999 0 0\n0 0 0\n", "more than the");
  expect_read_error("absurd.ply",
                    "ply\nformat binary_little_endian 1.0\nelement vertex 4000000000\nproperty float x\n"
                    "property float y\nproperty float z\nend_header\n",
                    "more than the");
  expect_read_error("truncated.ply",
                    "ply\nformat binary_little_endian 1.0\nelement vertex 2\nproperty float x\nproperty float y\n"
                    "property float z\nend_header\n123456789012",
                    "truncated");
  expect_read_error("noend.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n", "end_header");
  expect_read_error("noxyz.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float q\nend_header\n1\n",
                    "lacks x");
  expect_read_error("notply.ply", "PLY\n", "not a PLY");
  expect_read_error("unknown.stl", "solid\n", "unknown format");
  expect_read_error("nopoints.xyz", "# nothing\n", "no points");
  expect_read_error("missing_face_index.obj", "v 0 0 0\nf 1 x\n", "bad face index");
}

TEST(Io, UnreadableFile) {
  try {
    read_points(temp_dir() + "/does-not-exist.off");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("cannot open"), std::string::npos);
  }
}

TEST(Io, ADirectoryNamedLikeAFileIsAClearError) {
  const std::string dir = temp_dir() + "/folder.off";
  std::filesystem::create_directories(dir);
  try {
    read_points(dir);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("is a directory"), std::string::npos) << e.what();
  }
}

TEST(Io, MeshFaceIndexOutOfRange) {
  EXPECT_THROW(read_mesh(write_temp("bad.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n")), Error);
}

TEST(Io, FailedWriteLeavesNothingBehind) {
  const std::string dir = temp_dir() + "/no-such-folder";
  EXPECT_THROW(write_mesh(dir + "/m.ply", tetrahedron()), Error);
  EXPECT_FALSE(std::filesystem::exists(dir));
  EXPECT_THROW(write_mesh(temp_dir() + "/m.stl", tetrahedron()), Error);
  EXPECT_FALSE(std::filesystem::exists(temp_dir() + "/m.stl"));
  // An existing file is replaced whole, and no temporary is left next to it.
  const std::string path = temp_dir() + "/replace.off";
  write_mesh(path, tetrahedron());
  write_mesh(path, tetrahedron());
  std::size_t files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(temp_dir()))
    files += entry.path().string().find("replace.off") != std::string::npos;
  EXPECT_EQ(files, 1u);
}

TEST(Io, AssignmentFilesReadWithTheirCounts) {
  const std::pair<const char*, std::size_t> files[] = {{"sphere.off", 642},  {"cat.off", 366},
                                                       {"luigi.off", 2502},  {"hound.off", 12515},
                                                       {"horse.off", 48485}, {"bunny-500.off", 502},
                                                       {"bunny-1000.off", 1002}};
  for (const auto& [name, count] : files) {
    MLSURF_REQUIRE_DATA(path, std::string("assignment/") + name);
    const Point_cloud c = read_points(path);
    EXPECT_EQ(c.size(), count) << name;
    EXPECT_TRUE(c.has_valid_normals()) << name;
  }
}

TEST(Io, PlyVertexElementsAndCoordinatesThatCannotBePoints) {
  const std::string header = "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\nproperty float z\n";
  expect_read_error("two_vertex.ply",
                    header + "element vertex 1\nproperty float x\nproperty float y\nproperty float z\n"
                             "end_header\n0 0 0\n1 0 0\n0 1 0\n",
                    "a second 'vertex' element");
  expect_read_error("list_x.ply",
                    "ply\nformat ascii 1.0\nelement vertex 1\nproperty list uchar float x\nproperty float y\n"
                    "property float z\nend_header\n1 0.5 0 0\n",
                    "vertex property 'x' is a list");
}

TEST(Io, ASignalDuringAWriteLeavesNeitherTheTemporaryNorAPartialFile) {
  // A child holds an unfinished output, registered as write_file_atomically()
  // registers its temporary, and waits; each signal must remove the file and
  // then end the child as the signal would.
  for (int signal_number : {SIGINT, SIGTERM, SIGHUP}) {
    const std::string temporary = temp_dir() + "/signalled-" + std::to_string(signal_number) + ".ply.tmp";
    const std::string ready = temporary + ".ready";
    const pid_t child = ::fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
      remove_unfinished_outputs_on_signals();
      const internal::Unfinished_output unfinished(temporary);
      std::ofstream(temporary) << "half a mesh";
      std::ofstream(ready) << "1";
      for (;;) ::pause();
    }
    for (int wait = 0; wait < 500 && !std::filesystem::exists(ready); ++wait) ::usleep(10000);
    ASSERT_TRUE(std::filesystem::exists(temporary));
    ::kill(child, signal_number);
    int status = 0;
    ASSERT_EQ(::waitpid(child, &status, 0), child);
    EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == signal_number) << "status " << status;
    EXPECT_FALSE(std::filesystem::exists(temporary)) << temporary;
    std::filesystem::remove(ready);
  }
  // Without the registration the file stays: the test can fail.
  const std::string kept = temp_dir() + "/kept.tmp";
  std::ofstream(kept) << "x";
  remove_unfinished_outputs();
  EXPECT_TRUE(std::filesystem::exists(kept));
}

TEST(Io, ConcurrentWritesToOnePathEachSucceedWhole) {
  // Every call has its own temporary; the last rename wins, whole.
  const std::string path = temp_dir() + "/concurrent.off";
  std::atomic<int> failures{0};
  std::vector<std::thread> threads;
  for (int t = 0; t < 8; ++t)
    threads.emplace_back([&] {
      for (int i = 0; i < 25; ++i) try {
          write_mesh(path, tetrahedron());
        } catch (const Error&) {
          ++failures;
        }
    });
  for (std::thread& t : threads) t.join();
  EXPECT_EQ(failures.load(), 0);
  EXPECT_EQ(read_mesh(path).triangles.size(), tetrahedron().triangles.size());
  for (const auto& entry : std::filesystem::directory_iterator(temp_dir()))
    EXPECT_EQ(entry.path().string().find("concurrent.off.tmp"), std::string::npos) << entry.path();
}

TEST(Io, BinaryPlyTakesDoubleWhereFloatWouldLoseThePoints) {
  // A tetrahedron of side 1e-3 a million units from the origin (a
  // georeferenced scan), one beyond float's range, one below its normal
  // range: each comes back within a millionth of its extent, where float
  // would have merged vertices or written inf. An ordinary one stays float.
  struct Case {
    double offset, size;
    bool doubles;
  };
  for (const Case& c : {Case{0, 1, false}, Case{1e6, 1e-3, true}, Case{0, 1e39, true}, Case{0, 1e-36, true}, Case{0, 1e35, false}}) {
    Triangle_mesh m = tetrahedron();
    for (Point& p : m.vertices) p = Point(c.offset + p.x() * c.size, p.y() * c.size, p.z() * c.size);
    const std::string path = temp_dir() + "/precision.ply";
    write_mesh(path, m);
    std::ifstream in(path, std::ios::binary);
    std::string header;
    std::getline(in, header, 'e');  // enough to see the first property's type
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    EXPECT_EQ(text.find("property double x") != std::string::npos, c.doubles) << c.offset << " " << c.size;
    const Triangle_mesh back = read_mesh(path);
    ASSERT_EQ(back.vertices.size(), m.vertices.size());
    for (std::size_t i = 0; i < m.vertices.size(); ++i)
      EXPECT_LE(std::sqrt(CGAL::squared_distance(back.vertices[i], m.vertices[i])), 1e-6 * c.size)
          << c.offset << " " << c.size;
    write_points(path, m.vertices);
    const Point_cloud points = read_points(path);
    for (std::size_t i = 0; i < m.vertices.size(); ++i)
      EXPECT_LE(std::sqrt(CGAL::squared_distance(points.points[i], m.vertices[i])), 1e-6 * c.size);
  }
}
