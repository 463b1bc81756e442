#include <gtest/gtest.h>

#include <catena/version.hpp>
#include <hdf5.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <sstream>
#include <thread>

#include "Model_Model.hpp"
#include "Results_Xdmf.hpp"
#include "Results_Reader.hpp"
#include "Results_Writer.hpp"

namespace fs = std::filesystem;
using catena::model::Body;
using catena::model::Joint;
using catena::model::JointType;
using catena::model::Mat3;
using catena::model::ModelBuilder;
using catena::model::Vec3;
using catena::results::Layout;
using catena::results::ResultsReader;
using catena::results::ResultsWriter;

namespace {

/// Three bodies, joints declared out of topological order:
///   deck order: j_arm (base -> arm, revolute), j_base (ground -> base, free),
///               j_tip (arm -> tip, spherical)
///   model order: base (j_base), arm (j_arm), tip (j_tip); deck_order = {1, 0, 2}
catena::model::Model tinyModel()
{
  ModelBuilder b;
  auto body = [](const std::string& name, double m, Vec3 com, Vec3 moments) {
    Body bd;
    bd.name = name;
    bd.mass = m;
    bd.com = com;
    bd.inertia = moments.asDiagonal();
    return bd;
  };
  const int arm = b.addBody(body("arm", 2.0, Vec3(0.5, 0, 0), Vec3(0.01, 0.2, 0.2)));
  const int base = b.addBody(body("base", 10.0, Vec3(0, 0, 0.1), Vec3(1.0, 2.0, 2.5)));
  const int tip = b.addBody(body("tip", 0.5, Vec3(0, 0.1, 0), Vec3(0.003, 0.003, 0.004)));
  Joint j;
  j.name = "j_arm";
  j.type = JointType::Revolute;
  j.parent = base;
  j.child = arm;
  b.addJoint(j, Vec3::UnitY());
  j.name = "j_base";
  j.type = JointType::Free;
  j.parent = -1;
  j.child = base;
  b.addJoint(j);
  j.name = "j_tip";
  j.type = JointType::Spherical;
  j.parent = arm;
  j.child = tip;
  b.addJoint(j);
  b.setGravity(Vec3(0, 0, -9.81));
  return b.build();
}

std::string readBytes(const fs::path& p)
{
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

/// The value every test writes: row r, series s, column c.
double value(long long r, int s, int c) { return static_cast<double>(r) + 0.001 * c + 1000.0 * s; }

class ResultsTest : public ::testing::Test {
protected:
  void SetUp() override
  {
    std::string name = ::testing::UnitTest::GetInstance()->current_test_info()->name();
    for (char& ch : name)
      if (ch == '/') ch = '_';
    dir_ = fs::temp_directory_path() / ("catena_results_test_" + std::to_string(::getpid()) + "_" + name);
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override
  {
    std::error_code ec;
    if (!HasFailure()) fs::remove_all(dir_, ec);
  }
  std::string file(const std::string& name) const { return (dir_ / name).string(); }

  ResultsWriter::Options options(const std::string& name, bool swmr = true) const
  {
    ResultsWriter::Options o;
    o.path = file(name);
    o.swmr = swmr;
    return o;
  }

  fs::path dir_;
  const catena::model::Model model_ = tinyModel();
};

/// Standard series of the tests: ids 0..3.
void defineStandard(ResultsWriter& w)
{
  EXPECT_EQ(w.defineSeries("time", 1, "simulation time", "s"), 0);
  EXPECT_EQ(w.defineSeries("q", 3, "coordinates", "mixed", Layout::Matrix), 1);
  EXPECT_EQ(w.defineSeries("energy/total", 1, "total energy", "J"), 2);
  EXPECT_EQ(w.defineSeries("momentum/linear", 3, "linear momentum", "kg m/s"), 3);
}

void writeRow(ResultsWriter& w, long long r)
{
  w.beginRow();
  for (int s = 0; s < 4; ++s) {
    const int width = w.seriesWidth(s);
    double v[3];
    for (int c = 0; c < width; ++c) v[c] = value(r, s, c);
    w.set(s, v);
  }
  w.endRow();
}

void expectRows(const ResultsReader& rd, long long rows)
{
  const char* names[4] = {"time", "q", "energy/total", "momentum/linear"};
  const int widths[4] = {1, 3, 1, 3};
  for (int s = 0; s < 4; ++s) {
    SCOPED_TRACE(names[s]);
    const auto sr = rd.readSeries(names[s]);
    ASSERT_EQ(sr.rows, rows);
    ASSERT_EQ(sr.width, widths[s]);
    // every series holds at least rows_written rows
    EXPECT_GE(static_cast<long long>(rd.shape(names[s])[0]), rows);
    long long bad = 0;
    for (long long r = 0; r < rows; ++r)
      for (int c = 0; c < widths[s]; ++c) bad += sr.at(r, c) != value(r, s, c);
    EXPECT_EQ(bad, 0);
  }
}

/// What h5py/h5dump do: a plain read-only open.
bool plainOpenWorks(const std::string& path)
{
  H5E_auto2_t f;
  void* d;
  H5Eget_auto2(H5E_DEFAULT, &f, &d);
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  const hid_t id = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  H5Eset_auto2(H5E_DEFAULT, f, d);
  if (id < 0) return false;
  H5Fclose(id);
  return true;
}

}  // namespace

class ResultsModeTest : public ResultsTest, public ::testing::WithParamInterface<bool> {};

TEST_P(ResultsModeTest, RoundTripOfSeveralSeries)
{
  auto o = options("rt.h5", GetParam());
  o.flushInterval = 64;
  o.chunkRows = 100;
  {
    ResultsWriter w(o, model_, "<deck/>", "rt.xml");
    defineStandard(w);
    for (long long r = 0; r < 1000; ++r) writeRow(w, r);
    EXPECT_EQ(w.rowsWritten(), 1000);
    EXPECT_EQ(w.rowsFlushed(), 960);
    w.close();
    EXPECT_FALSE(w.isOpen());
    w.close();  // no-op
  }
  EXPECT_TRUE(plainOpenWorks(o.path)) << "a finished file must open with any HDF5 reader";
  ResultsReader rd(o.path);
  EXPECT_FALSE(rd.openedWhileMarkedWriting());
  EXPECT_EQ(rd.status(), "complete");
  EXPECT_EQ(rd.rowsWritten(), 1000);
  expectRows(rd, 1000);
  const auto list = rd.listSeries();
  EXPECT_EQ(list, (std::vector<std::string>{"energy/total", "momentum/linear", "q", "time"}));
  EXPECT_EQ(rd.shape("time"), (std::vector<unsigned long long>{1000}));  // width 1: 1-D
  EXPECT_EQ(rd.shape("q"), (std::vector<unsigned long long>{1000, 3}));
  EXPECT_EQ(rd.stringAttribute("energy/total", "description"), "total energy");
  EXPECT_EQ(rd.stringAttribute("energy/total", "units"), "J");
  EXPECT_EQ(rd.stringAttribute("momentum/linear", "units"), "kg m/s");
  EXPECT_EQ(rd.stringAttribute("/", "crash_safety"), GetParam() ? "swmr" : "flush");
  EXPECT_EQ(rd.intAttribute("/", "flush_interval"), 64);
}

TEST_P(ResultsModeTest, UnsetValuesAreNaN)
{
  const auto o = options("nan.h5", GetParam());
  {
    ResultsWriter w(o, model_, "", "");
    const int a = w.defineSeries("a", 1, "", "");
    w.defineSeries("group/b", 2, "", "");
    for (int r = 0; r < 5; ++r) {
      w.beginRow();
      w.set(a, 1.0 * r);
      if (r % 2 == 0) w.set("group/b", std::vector<double>{10.0 * r, 20.0 * r});
      w.endRow();
    }
    w.close();
  }
  ResultsReader rd(o.path);
  const auto a = rd.readSeries("a");
  const auto b = rd.readSeries("group/b");
  ASSERT_EQ(a.rows, 5);
  ASSERT_EQ(b.rows, 5);
  for (int r = 0; r < 5; ++r) {
    EXPECT_EQ(a.at(r), r);
    for (int c = 0; c < 2; ++c) {
      if (r % 2 == 0)
        EXPECT_EQ(b.at(r, c), 10.0 * (c + 1) * r);
      else
        EXPECT_TRUE(std::isnan(b.at(r, c))) << r << "," << c;
    }
  }
}

TEST_P(ResultsModeTest, SeriesDefinedLateHoldsNaNForEarlierRows)
{
  auto o = options("late.h5", GetParam());
  o.flushInterval = 4;
  {
    ResultsWriter w(o, model_, "", "");
    const int a = w.defineSeries("a", 1, "", "");
    for (int r = 0; r < 10; ++r) {
      w.beginRow();
      w.set(a, r);
      w.endRow();
    }
    const int b = w.defineSeries("solver/iterations", 1, "Newton iterations", "");
    for (int r = 10; r < 15; ++r) {
      w.beginRow();
      w.set(a, r);
      w.set(b, 100.0 + r);
      w.endRow();
    }
    w.close("complete");
  }
  ResultsReader rd(o.path);
  const auto a = rd.readSeries("a");
  const auto b = rd.readSeries("solver/iterations");
  ASSERT_EQ(a.rows, 15);
  ASSERT_EQ(b.rows, 15);
  for (int r = 0; r < 15; ++r) {
    EXPECT_EQ(a.at(r), r);
    if (r < 10)
      EXPECT_TRUE(std::isnan(b.at(r)));
    else
      EXPECT_EQ(b.at(r), 100.0 + r);
  }
  EXPECT_EQ(rd.stringAttribute("solver/iterations", "description"), "Newton iterations");
}

/// The core crash-safety test: rows up to the last flush survive a SIGKILL.
TEST_P(ResultsModeTest, SigkillKeepsEveryFlushedRow)
{
  auto o = options("killed.h5", GetParam());
  o.flushInterval = 1000;  // only the explicit flush below
  o.chunkRows = 64;
  int fds[2];
  ASSERT_EQ(::pipe(fds), 0);
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    ::close(fds[0]);
    try {
      ResultsWriter w(o, model_, "<deck/>", "deck.xml");
      defineStandard(w);
      for (long long r = 0; r < 250; ++r) writeRow(w, r);
      w.flush();
      for (long long r = 250; r < 750; ++r) writeRow(w, r);  // never flushed
      w.beginRow();                                          // and a row left open
      w.set(0, -1.0);
      const char c = 'k';
      if (::write(fds[1], &c, 1) != 1) ::_exit(4);
      for (;;) ::pause();
    } catch (...) {
      ::_exit(3);
    }
  }
  ::close(fds[1]);
  char c = 0;
  const ssize_t n = ::read(fds[0], &c, 1);
  ::close(fds[0]);
  ASSERT_EQ(::kill(pid, SIGKILL), 0);
  int st = 0;
  ASSERT_EQ(::waitpid(pid, &st, 0), pid);
  ASSERT_EQ(n, 1) << "the child failed before being killed";
  ASSERT_TRUE(WIFSIGNALED(st) && WTERMSIG(st) == SIGKILL);

  // a SWMR file stays marked as open for writing; the flush-only file does not
  EXPECT_EQ(plainOpenWorks(o.path), !GetParam());
  ResultsReader rd(o.path);
  EXPECT_EQ(rd.openedWhileMarkedWriting(), GetParam());
  EXPECT_EQ(rd.status(), "running");
  EXPECT_EQ(rd.rowsWritten(), 250);
  expectRows(rd, 250);
  EXPECT_EQ(rd.readStrings("model/body_names"), (std::vector<std::string>{"base", "arm", "tip"}));
}

/// Kills at random moments (also inside flushes) while rows are streaming.
/// Only SWMR promises this: without it HDF5 does not order the metadata
/// writes inside one H5Fflush, and a kill there left, in about one run in
/// seven, a chunk index pointing past the end of allocation or a chunk of
/// stale rows (see Results_Writer.hpp). The flush-only mode is held to what
/// it does promise, a kill between flushes (SigkillKeepsEveryFlushedRow).
TEST_F(ResultsTest, SigkillAtRandomMomentsLeavesAConsistentSwmrFile)
{
  std::mt19937 rng(12345);
  std::uniform_int_distribution<int> delayUs(500, 40000);
  long long maxRows = 0;
  for (int iter = 0; iter < 12; ++iter) {
    SCOPED_TRACE("iteration " + std::to_string(iter));
    auto o = options("random.h5", /*swmr=*/true);
    o.overwrite = true;
    o.flushInterval = 3;
    o.chunkRows = 16;
    fs::remove(o.path);
    int fds[2];
    ASSERT_EQ(::pipe(fds), 0);
    const pid_t pid = ::fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
      ::close(fds[0]);
      try {
        ResultsWriter w(o, model_, "<deck/>", "deck.xml");
        defineStandard(w);
        const char c = 'k';
        if (::write(fds[1], &c, 1) != 1) ::_exit(4);
        for (long long r = 0;; ++r) writeRow(w, r);
      } catch (...) {
        ::_exit(3);
      }
    }
    ::close(fds[1]);
    char c = 0;
    const ssize_t n = ::read(fds[0], &c, 1);
    ::close(fds[0]);
    std::this_thread::sleep_for(std::chrono::microseconds(delayUs(rng)));
    ::kill(pid, SIGKILL);
    int st = 0;
    ASSERT_EQ(::waitpid(pid, &st, 0), pid);
    ASSERT_EQ(n, 1);
    ASSERT_TRUE(WIFSIGNALED(st)) << "exit status " << WEXITSTATUS(st);
    if (!fs::exists(o.path)) continue;  // killed before the first row: nothing published
    ResultsReader rd(o.path);
    const long long rows = rd.rowsWritten();
    EXPECT_GE(rows, 0);
    EXPECT_EQ(rows % 3, 0);
    maxRows = std::max(maxRows, rows);
    expectRows(rd, rows);
  }
  EXPECT_GT(maxRows, 0) << "no kill landed after the first flush";
}

/// Killed while the model and the series are being set up (before the first
/// row): no half-written file appears at the path; an existing one stays.
TEST_P(ResultsModeTest, SigkillDuringStartupLeavesNoBrokenFile)
{
  for (const bool overwrite : {false, true}) {
    SCOPED_TRACE(overwrite ? "overwrite" : "new file");
    auto o = options(overwrite ? "startup_old.h5" : "startup_new.h5", GetParam());
    o.overwrite = overwrite;
    std::string before;
    if (overwrite) {
      ResultsWriter w(o, model_, "<old/>", "old.xml");
      defineStandard(w);
      for (int r = 0; r < 5; ++r) writeRow(w, r);
      w.close();
      before = readBytes(o.path);
    }
    int fds[2];
    ASSERT_EQ(::pipe(fds), 0);
    const pid_t pid = ::fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
      ::close(fds[0]);
      try {
        ResultsWriter w(o, model_, "<new/>", "new.xml");
        defineStandard(w);
        const char c = 'k';
        if (::write(fds[1], &c, 1) != 1) ::_exit(4);
        for (;;) ::pause();
      } catch (...) {
        ::_exit(3);
      }
    }
    ::close(fds[1]);
    char c = 0;
    const ssize_t n = ::read(fds[0], &c, 1);
    ::close(fds[0]);
    ::kill(pid, SIGKILL);
    int st = 0;
    ASSERT_EQ(::waitpid(pid, &st, 0), pid);
    ASSERT_EQ(n, 1);
    if (overwrite) {
      EXPECT_EQ(readBytes(o.path), before);
      EXPECT_EQ(ResultsReader(o.path).readString("model/deck.xml"), "<old/>");
    } else {
      EXPECT_FALSE(fs::exists(o.path));
    }
    EXPECT_TRUE(fs::exists(o.path + ".partial"));
    // the next run replaces the leftover
    o.overwrite = true;
    ResultsWriter w(o, model_, "<next/>", "next.xml");
    w.defineSeries("x", 1, "", "");
    w.beginRow();
    w.set("x", 1.0);
    w.endRow();
    w.close();
    EXPECT_FALSE(fs::exists(o.path + ".partial"));
    ResultsReader rd(o.path);
    EXPECT_EQ(rd.readString("model/deck.xml"), "<next/>");
    EXPECT_EQ(rd.rowsWritten(), 1);
  }
}

INSTANTIATE_TEST_SUITE_P(CrashSafety, ResultsModeTest, ::testing::Values(true, false),
                         [](const auto& info) { return info.param ? "Swmr" : "FlushOnly"; });

TEST_F(ResultsTest, RefusesToOverwriteAndLeavesTheFileUntouched)
{
  const auto o = options("keep.h5");
  {
    ResultsWriter w(o, model_, "<first/>", "first.xml");
    defineStandard(w);
    for (int r = 0; r < 7; ++r) writeRow(w, r);
    w.close();
  }
  const std::string before = readBytes(o.path);
  const auto mtime = fs::last_write_time(o.path);
  try {
    ResultsWriter w(o, model_, "<second/>", "second.xml");
    FAIL() << "expected std::runtime_error";
  } catch (const std::runtime_error& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(o.path), std::string::npos) << msg;
    EXPECT_NE(msg.find("Overwrite"), std::string::npos) << msg;
    EXPECT_NE(msg.find("--overwrite"), std::string::npos) << msg;
  }
  EXPECT_EQ(readBytes(o.path), before);
  EXPECT_EQ(fs::last_write_time(o.path), mtime);

  // a file that is not HDF5 at all is not touched either
  const std::string text = file("notes.txt");
  std::ofstream(text) << "my notes\n";
  auto o2 = options("notes.txt");
  EXPECT_THROW(ResultsWriter(o2, model_, "", ""), std::runtime_error);
  EXPECT_EQ(readBytes(text), "my notes\n");
}

TEST_F(ResultsTest, OverwriteReplacesTheFile)
{
  auto o = options("replace.h5");
  {
    ResultsWriter w(o, model_, "<first/>", "first.xml");
    defineStandard(w);
    for (int r = 0; r < 7; ++r) writeRow(w, r);
    w.close();
  }
  o.overwrite = true;
  {
    ResultsWriter w(o, model_, "<second/>", "second.xml");
    w.defineSeries("other", 2, "", "");
    w.beginRow();
    w.set("other", std::vector<double>{1, 2});
    w.endRow();
    w.close();
  }
  ResultsReader rd(o.path);
  EXPECT_EQ(rd.listSeries(), (std::vector<std::string>{"other"}));
  EXPECT_EQ(rd.readString("model/deck.xml"), "<second/>");
  EXPECT_EQ(rd.stringAttribute("model", "deck_path"), "second.xml");
  EXPECT_EQ(rd.rowsWritten(), 1);

  // and a plain file is replaced too
  const std::string text = file("plain.dat");
  std::ofstream(text) << "junk";
  auto o2 = options("plain.dat");
  o2.overwrite = true;
  ResultsWriter(o2, model_, "", "").close();
  EXPECT_EQ(ResultsReader(text).status(), "complete");
}

TEST_F(ResultsTest, ModelDescription)
{
  const std::string deck = "<ParameterList name=\"Catena\">\n  <Parameter name=\"x\" value=\"1\"/>\n</ParameterList>\n";
  const auto o = options("model.h5");
  ResultsWriter(o, model_, deck, "/decks/tiny.xml").close();
  ResultsReader rd(o.path);
  EXPECT_EQ(rd.intAttribute("model", "nbody"), 3);
  EXPECT_EQ(rd.intAttribute("model", "nq"), 12);
  EXPECT_EQ(rd.intAttribute("model", "nv"), 10);
  EXPECT_EQ(rd.doubleAttribute("model", "gravity"), (std::vector<double>{0, 0, -9.81}));
  EXPECT_EQ(rd.stringAttribute("model", "catena_version"), CATENA_VERSION_STRING);  // the project's, from CMake
  EXPECT_EQ(rd.stringAttribute("model", "deck_path"), "/decks/tiny.xml");
  EXPECT_EQ(rd.readString("model/deck.xml"), deck);

  EXPECT_EQ(rd.readStrings("model/body_names"), (std::vector<std::string>{"base", "arm", "tip"}));
  EXPECT_EQ(rd.readStrings("model/joint_names"),
            (std::vector<std::string>{"j_base", "j_arm", "j_tip"}));
  EXPECT_EQ(rd.readStrings("model/joint_types"),
            (std::vector<std::string>{"Free", "Revolute", "Spherical"}));
  EXPECT_EQ(rd.readDoubles("model/masses"), (std::vector<double>{10.0, 2.0, 0.5}));
  EXPECT_EQ(rd.shape("model/com"), (std::vector<unsigned long long>{3, 3}));
  EXPECT_EQ(rd.readDoubles("model/com"), (std::vector<double>{0, 0, 0.1, 0.5, 0, 0, 0, 0.1, 0}));
  EXPECT_EQ(rd.shape("model/inertia"), (std::vector<unsigned long long>{3, 3, 3}));
  const auto I = rd.readDoubles("model/inertia");
  ASSERT_EQ(I.size(), 27u);
  for (int k = 0; k < 3; ++k)
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) EXPECT_EQ(I[9 * k + 3 * r + c], model_.body(k).inertia(r, c));
  EXPECT_EQ(I[9 * 0 + 4], 2.0);  // base Iyy
  EXPECT_EQ(rd.readInts("model/parent"), (std::vector<long long>{-1, 0, 1}));
  EXPECT_EQ(rd.readInts("model/q_adr"), (std::vector<long long>{0, 7, 8}));
  EXPECT_EQ(rd.readInts("model/q_num"), (std::vector<long long>{7, 1, 4}));
  EXPECT_EQ(rd.readInts("model/v_adr"), (std::vector<long long>{0, 6, 7}));
  EXPECT_EQ(rd.readInts("model/v_num"), (std::vector<long long>{6, 1, 3}));
  EXPECT_EQ(rd.readInts("model/deck_order"), (std::vector<long long>{1, 0, 2}));
  const auto qn = rd.readStrings("model/coordinate_names");
  ASSERT_EQ(qn.size(), 12u);
  EXPECT_EQ(qn[0], "j_base.q0");
  EXPECT_EQ(qn[6], "j_base.q6");
  EXPECT_EQ(qn[7], "j_arm.q0");
  EXPECT_EQ(qn[11], "j_tip.q3");
  const auto vn = rd.readStrings("model/speed_names");
  ASSERT_EQ(vn.size(), 10u);
  EXPECT_EQ(vn[5], "j_base.v5");
  EXPECT_EQ(vn[6], "j_arm.v0");
  EXPECT_EQ(vn[9], "j_tip.v2");
  EXPECT_EQ(rd.stringAttribute("model/masses", "units"), "kg");
  EXPECT_TRUE(rd.listSeries().empty());
}

TEST_F(ResultsTest, StatusMessagesAndDestructor)
{
  {
    ResultsWriter w(options("err.h5"), model_, "", "");
    w.close("error: step size underflow at t = 1.25");
  }
  EXPECT_EQ(ResultsReader(file("err.h5")).status(), "error: step size underflow at t = 1.25");
  {
    ResultsWriter w(options("dtor.h5"), model_, "", "");
    w.defineSeries("x", 1, "", "");
    w.beginRow();
    w.set("x", 3.0);
    w.endRow();
    w.beginRow();  // unfinished row: dropped
  }
  ResultsReader rd(file("dtor.h5"));
  EXPECT_EQ(rd.status().rfind("interrupted", 0), 0u) << rd.status();
  EXPECT_EQ(rd.readSeries("x").rows, 1);
  EXPECT_EQ(rd.readSeries("x").at(0), 3.0);
}

TEST_F(ResultsTest, FlushInsideARowKeepsTheOpenRow)
{
  const auto o = options("midrow.h5");
  ResultsWriter w(o, model_, "", "");
  w.defineSeries("x", 2, "", "");
  w.beginRow();
  w.set("x", std::vector<double>{1, 2});
  w.endRow();
  w.beginRow();
  w.set("x", std::vector<double>{3, 4});
  w.flush();
  EXPECT_EQ(w.rowsFlushed(), 1);
  w.endRow();
  w.close();
  const auto x = ResultsReader(o.path).readSeries("x");
  ASSERT_EQ(x.rows, 2);
  EXPECT_EQ(x.values, (std::vector<double>{1, 2, 3, 4}));
}

TEST_F(ResultsTest, WidthOneMatrixAndWidthZero)
{
  const auto o = options("shapes.h5");
  {
    ResultsWriter w(o, model_, "", "");
    w.defineSeries("q", 1, "", "", Layout::Matrix);
    w.defineSeries("empty", 0, "", "");
    for (int r = 0; r < 3; ++r) {
      w.beginRow();
      w.set("q", 0.5 * r);
      w.set("empty", static_cast<const double*>(nullptr));
      w.endRow();
    }
    w.close();
  }
  ResultsReader rd(o.path);
  EXPECT_EQ(rd.shape("q"), (std::vector<unsigned long long>{3, 1}));
  EXPECT_EQ(rd.shape("empty"), (std::vector<unsigned long long>{3, 0}));
  EXPECT_EQ(rd.readSeries("q").values, (std::vector<double>{0, 0.5, 1.0}));
  EXPECT_EQ(rd.readSeries("empty").rows, 3);
}

TEST_F(ResultsTest, TablesAndTheXdmfFile)
{
  const auto o = options("visual.h5");
  {
    ResultsWriter w(o, model_, "", "");
    w.defineSeries("time", 1, "", "s");
    w.defineSeries("visual/points", 6, "", "m", Layout::Matrix);
    // one line between two points
    w.writeTable("visual/topology", std::vector<int>{2, 2, 0, 1}, {4}, "cells");
    w.writeTable("visual/cell_body", std::vector<int>{0}, {1}, "bodies");
    w.writeTable("visual/box_size", std::vector<double>{0.1, 0.2, 0.3}, {1, 3}, "edges");
    EXPECT_THROW(w.writeTable("visual/bad", std::vector<int>{1, 2, 3}, {2, 2}, ""), std::invalid_argument);
    for (int r = 0; r < 3; ++r) {
      w.beginRow();
      w.set("time", 0.5 * r);
      const std::vector<double> p = {0, 0, 0, 1.0 * r, 0, 0};
      w.set("visual/points", p);
      w.endRow();
    }
    w.close();
  }
  ResultsReader rd(o.path);
  EXPECT_EQ(rd.readInts("visual/topology"), (std::vector<long long>{2, 2, 0, 1}));
  EXPECT_EQ(rd.shape("visual/box_size"), (std::vector<unsigned long long>{1, 3}));
  EXPECT_EQ(rd.stringAttribute("visual/cell_body", "description"), "bodies");

  const std::string x = catena::results::writeXdmf(o.path);
  EXPECT_EQ(x, file("visual.xdmf"));
  const std::string text = readBytes(x);
  // one grid per row, each pointing at its row of /visual/points by the file's name
  std::size_t grids = 0;
  for (std::size_t at = text.find("<Time Value="); at != std::string::npos; at = text.find("<Time Value=", at + 1)) ++grids;
  EXPECT_EQ(grids, 3u);
  EXPECT_NE(text.find("<Time Value=\"0.5\"/>"), std::string::npos);
  EXPECT_NE(text.find(">2 0 1 1 1 6</DataItem>"), std::string::npos);
  EXPECT_NE(text.find(">visual.h5:/visual/points</DataItem>"), std::string::npos);
  EXPECT_EQ(text.find(dir_.string()), std::string::npos);  // no absolute path: the two files travel together
  EXPECT_EQ(catena::results::xdmfPathFor("a/b.h5"), "a/b.xdmf");
  EXPECT_EQ(catena::results::xdmfPathFor("b.hdf5"), "b.hdf5.xdmf");
}

TEST_F(ResultsTest, UsageErrors)
{
  ResultsWriter w(options("errors.h5"), model_, "", "");
  const int x = w.defineSeries("x", 2, "", "");
  EXPECT_THROW(w.defineSeries("x", 1, "", ""), std::invalid_argument);
  EXPECT_THROW(w.defineSeries("/x", 1, "", ""), std::invalid_argument);
  EXPECT_THROW(w.defineSeries("x/y", 1, "", ""), std::invalid_argument);
  EXPECT_THROW(w.defineSeries("model/extra", 1, "", ""), std::invalid_argument);
  EXPECT_THROW(w.defineSeries("", 1, "", ""), std::invalid_argument);
  EXPECT_THROW(w.defineSeries("a//b", 1, "", ""), std::invalid_argument);
  EXPECT_THROW(w.defineSeries("neg", -1, "", ""), std::invalid_argument);
  w.defineSeries("g/a", 1, "", "");
  EXPECT_THROW(w.defineSeries("g", 1, "", ""), std::invalid_argument);
  EXPECT_TRUE(w.hasSeries("g/a"));
  EXPECT_FALSE(w.hasSeries("g"));
  EXPECT_THROW(w.set(x, 1.0), std::logic_error);  // outside a row
  EXPECT_THROW(w.endRow(), std::logic_error);
  w.beginRow();
  EXPECT_THROW(w.beginRow(), std::logic_error);
  EXPECT_THROW(w.set("nope", 1.0), std::invalid_argument);
  EXPECT_THROW(w.set(x, 1.0), std::invalid_argument);  // width 2
  EXPECT_THROW(w.set("x", std::vector<double>{1}), std::invalid_argument);
  EXPECT_THROW(w.set(99, 1.0), std::invalid_argument);
  EXPECT_THROW(w.defineSeries("late", 1, "", ""), std::logic_error);  // inside a row
  w.endRow();
  w.close();
  EXPECT_THROW(w.beginRow(), std::logic_error);

  ResultsWriter::Options bad = options("bad.h5");
  bad.flushInterval = 0;
  EXPECT_THROW(ResultsWriter(bad, model_, "", ""), std::invalid_argument);
  EXPECT_THROW(ResultsReader(file("missing.h5")), std::runtime_error);
  std::ofstream(file("text.h5")) << "not hdf5";
  EXPECT_THROW(ResultsReader(file("text.h5")), std::runtime_error);
}

TEST_F(ResultsTest, AFailedStartReplacesNothing)
{
  // with overwrite, a run that fails before its first row leaves the old file as it was
  auto o = options("kept.h5");
  {
    ResultsWriter w(o, model_, "<first/>", "first.xml");
    defineStandard(w);
    for (int r = 0; r < 3; ++r) writeRow(w, r);
    w.close();
  }
  o.overwrite = true;
  {
    ResultsWriter w(o, model_, "<second/>", "second.xml");
    defineStandard(w);
    w.close("failed: the solver did not converge at t = 0");
  }
  ResultsReader rd(o.path);
  EXPECT_EQ(rd.readString("model/deck.xml"), "<first/>");
  EXPECT_EQ(rd.rowsWritten(), 3);
  EXPECT_EQ(rd.status(), "complete");
  EXPECT_FALSE(std::filesystem::exists(o.path + ".partial"));
}

TEST_F(ResultsTest, NeverOverTheDeck)
{
  // the results file may not be the deck it comes from, overwrite or not
  const std::string deck = file("deck.xml");
  std::ofstream(deck) << "<ParameterList name=\"Catena\"/>";
  auto o = options("deck.xml");
  o.overwrite = true;
  EXPECT_THROW(ResultsWriter(o, model_, "<ParameterList name=\"Catena\"/>", deck), std::runtime_error);
  std::ifstream in(deck);
  EXPECT_EQ(std::string(std::istreambuf_iterator<char>(in), {}), "<ParameterList name=\"Catena\"/>");
}
