#include "stlio/eval/plot.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <vector>

#include "stlio/eval/plot_window.hpp"

namespace stlio::eval {
namespace {

namespace fs = std::filesystem;

// A private temporary folder, removed with everything in it when this goes out of scope.
class TempDir {
 public:
  TempDir() {
    std::string pattern = (fs::temp_directory_path() / "stlio-eval-XXXXXX").string();
    std::vector<char> buf(pattern.begin(), pattern.end());
    buf.push_back('\0');
    if (mkdtemp(buf.data()) == nullptr) {
      throw fs::filesystem_error("mkdtemp", std::error_code(errno, std::generic_category()));
    }
    path_ = buf.data();
  }
  ~TempDir() {
    std::error_code ignored;
    fs::remove_all(path_, ignored);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

void writeData(const TrajectoryMetrics& m, const fs::path& dir) {
  std::ofstream path_file(dir / "path.dat");
  std::ofstream error_file(dir / "error.dat");
  path_file.precision(10);
  error_file.precision(10);
  for (size_t k = 0; k < m.times.size(); ++k) {
    path_file << m.gt_positions[k].x() << ' ' << m.gt_positions[k].y() << ' '
              << m.aligned_positions[k].x() << ' ' << m.aligned_positions[k].y() << '\n';
    error_file << m.times[k] - m.time_start << ' ' << m.errors[k] << '\n';
  }
}

// Left: the top view at one scale on both axes in a square window (plot_window.hpp), its legend
// above the panel where it cannot cover the curves. Right: the position error over time.
void writeScript(const TrajectoryMetrics& m, const fs::path& dir) {
  const TopViewWindow w = topViewWindow(m.gt_positions, m.aligned_positions);
  std::ofstream s(dir / "plot.gp");
  s << "set terminal pngcairo size 1600,800 font 'sans,11'\n"
       "set output 'plot.png'\n"
       "set multiplot layout 1,2\n"
       "set grid\n";

  s.precision(10);  // the window's bounds may be large map coordinates
  s << "set title 'top view (x-y)'\n"
       "set xlabel 'x [m]'\n"
       "set ylabel 'y [m]'\n"
       "set size ratio -1\n";
  s << "set xrange [" << w.x_min << ":" << w.x_max << "]\n";
  s << "set yrange [" << w.y_min << ":" << w.y_max << "]\n";
  s << "set key outside top center horizontal\n"
       "plot 'path.dat' using 1:2 with lines lw 2 lc rgb '#606060' title 'ground truth', \\\n"
       "     'path.dat' using 3:4 with lines lw 1.5 lc rgb '#d62728' title 'estimate (aligned)'\n";

  s.precision(4);
  s << "set size noratio\n"
       "set autoscale xy\n"
       "set title 'position error after alignment (ATE RMSE "
    << m.ate.rmse << " m)'\n"
    << "set xlabel 'time since first matched pose [s]'\n"
       "set ylabel 'error [m]'\n"
       "set key off\n"
       "plot 'error.dat' using 1:2 with lines lw 1.5 lc rgb '#1f77b4'\n"
       "unset multiplot\n";
}

// Runs `gnuplot plot.gp` inside dir; returns the exit status, 127 when gnuplot cannot be run.
int runGnuplot(const fs::path& dir) {
  const pid_t pid = fork();
  if (pid < 0) return -1;
  if (pid == 0) {
    if (chdir(dir.c_str()) != 0) _exit(126);
    char prog[] = "gnuplot";
    char script[] = "plot.gp";
    char* argv[] = {prog, script, nullptr};
    execvp(prog, argv);
    _exit(127);
  }
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) return -1;
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace

PlotResult writePlot(const TrajectoryMetrics& metrics, const std::string& png_path,
                     std::string* message) {
  try {
    const TempDir dir;
    writeData(metrics, dir.path());
    writeScript(metrics, dir.path());
    const int rc = runGnuplot(dir.path());
    if (rc == 127) {
      *message = "gnuplot not found (install gnuplot-nox); no plot written";
      return PlotResult::kGnuplotMissing;
    }
    const fs::path png = dir.path() / "plot.png";
    if (rc != 0 || !fs::exists(png) || fs::file_size(png) == 0) {
      *message = "gnuplot failed (exit status " + std::to_string(rc) + "); no plot written";
      return PlotResult::kFailed;
    }
    fs::copy_file(png, png_path, fs::copy_options::overwrite_existing);
    return PlotResult::kWritten;
  } catch (const std::exception& e) {
    *message = std::string("cannot write the plot ") + png_path + ": " + e.what();
    return PlotResult::kFailed;
  }
}

}  // namespace stlio::eval
