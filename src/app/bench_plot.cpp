// mode13 bench's Pareto front and plot (bench_plot.hpp).
#include "bench_plot.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <sstream>
#include <string_view>

#include "mode13/files.hpp"
#include "mode13/image_io.hpp"

namespace mode13::app {
namespace {

// Times within this fraction are taken as equal: the noise of a shared 2-core machine.
constexpr double kTimeTolerance = 0.03;

// The names a panel of the plot prints, one per setting ("" for none), so that no two
// overprint. Each name is a box to the right of its point, in fractions of the panel
// (a character of the 8-point font is about 1 % of its width, a line 3 % of its height);
// taking the default first, then the Pareto front, then the rest, a name is printed only
// where its box meets no box already printed, and that one then says how many it hides
// ("default +9"; every setting is in the table and the CSV).
std::vector<std::string> plot_labels(const std::vector<Summary>& s, double Summary::*error) {
  auto [t_low, t_high] = std::minmax_element(s.begin(), s.end(), [](const Summary& a, const Summary& b) {
    return a.time_ns < b.time_ns;
  });
  auto [e_low, e_high] = std::minmax_element(s.begin(), s.end(), [&](const Summary& a, const Summary& b) {
    return a.*error < b.*error;
  });
  // (Plain copies: a lambda capturing a structured binding is C++20, which Clang has from 16.)
  const double t_least = t_low->time_ns, e_least = (*e_low).*error;
  const double t_range = 1.3 * std::max(t_high->time_ns - t_least, 1.0);
  const double e_range = 1.15 * std::max((*e_high).*error - e_least, 1e-9);
  struct Box {
    double x0, x1, y0, y1;
  };
  auto box_of = [&](size_t i, size_t chars) {
    const double x = (s[i].time_ns - t_least) / t_range, y = (s[i].*error - e_least) / e_range;
    return Box{x, x + 0.0095 * (chars + 4), y, y + 0.03};
  };
  std::vector<size_t> order(s.size());
  for (size_t i = 0; i < s.size(); ++i) order[i] = i;
  auto rank = [&](size_t i) { return s[i].setting == "default" ? 0 : s[i].pareto ? 1 : 2; };
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return rank(a) < rank(b); });
  std::vector<size_t> printed;
  std::vector<int> hidden(s.size(), 0);
  for (size_t i : order) {
    const Box mine = box_of(i, s[i].setting.size());
    bool clear = true;
    for (size_t j : printed) {
      const Box other = box_of(j, s[j].setting.size());
      if (mine.x0 < other.x1 && other.x0 < mine.x1 && mine.y0 < other.y1 && other.y0 < mine.y1) {
        ++hidden[j];
        clear = false;
        break;
      }
    }
    if (clear) printed.push_back(i);
  }
  std::vector<std::string> labels(s.size());
  for (size_t i : printed) labels[i] = s[i].setting + (hidden[i] > 0 ? " +" + std::to_string(hidden[i]) : "");
  return labels;
}

// gnuplot's 1400x700 PNG is some 100 KB.
constexpr size_t kMaxPlotBytes = size_t{64} << 20;

// A private folder (mkdtemp) for gnuplot's files, removed with them.
class ScratchFolder {
 public:
  ScratchFolder() {
    std::error_code error;
    const std::filesystem::path base = std::filesystem::temp_directory_path(error);
    std::string pattern = (error ? std::filesystem::path("/tmp") : base).string() + "/mode13-plot-XXXXXX";
    if (::mkdtemp(pattern.data()) == nullptr)
      throw IoError(pattern + ": cannot make a scratch folder for gnuplot: " + std::strerror(errno));
    path_ = pattern;
  }
  ~ScratchFolder() {
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }
  ScratchFolder(const ScratchFolder&) = delete;
  ScratchFolder& operator=(const ScratchFolder&) = delete;
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

// Text for a gnuplot string in single quotes (noenhanced): only characters that cannot end
// it or mean anything to gnuplot, which the settings' names ("light=object") keep; any other
// becomes '?'.
std::string gnuplot_text(const std::string& text) {
  std::string out = text;
  for (char& c : out)
    if (!std::isalnum(static_cast<unsigned char>(c)) && std::string_view(" _,.:()+-=").find(c) == std::string_view::npos)
      c = '?';
  return out;
}

// Runs `gnuplot plot.gp` in `folder`, without a shell (posix_spawnp: the arguments are an
// array; stdin /dev/null; gnuplot's messages go to stderr). IoError naming `png` unless it
// exits 0.
void run_gnuplot(const std::string& folder, const std::string& png) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addchdir_np(&actions, folder.c_str());
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  std::string program = "gnuplot", script = "plot.gp";
  char* argv[] = {program.data(), script.data(), nullptr};
  pid_t pid = -1;
  const int started = posix_spawnp(&pid, "gnuplot", &actions, nullptr, argv, environ);
  posix_spawn_file_actions_destroy(&actions);
  if (started != 0)
    throw IoError(png + ": cannot run gnuplot: " + std::strerror(started) +
                  " (tools/setup installs gnuplot-nox)");
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) throw IoError(png + ": cannot wait for gnuplot: " + std::strerror(errno));
  }
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
    throw IoError(png + ": gnuplot failed (" +
                  (WIFEXITED(status) ? "exit status " + std::to_string(WEXITSTATUS(status))
                                     : "signal " + std::to_string(WTERMSIG(status))) + ")");
}

}  // namespace

void mark_pareto(std::vector<Summary>& s) {
  for (Summary& a : s) {
    a.pareto = true;
    for (const Summary& b : s) {
      if (&a == &b) continue;
      const bool no_slower = b.time_ns <= a.time_ns * (1 + kTimeTolerance);
      const bool no_worse = b.shade <= a.shade && b.coverage <= a.coverage;
      const bool better = b.time_ns < a.time_ns * (1 - kTimeTolerance) || b.shade < a.shade ||
                          b.coverage < a.coverage;
      if (no_slower && no_worse && better) {
        a.pareto = false;
        break;
      }
    }
  }
}

std::string plot(const std::string& png, const std::vector<Summary>& summary, const std::string& title) {
  const ScratchFolder folder;
  std::ostringstream all, front;
  std::vector<Summary> sorted = summary;
  std::sort(sorted.begin(), sorted.end(), [](const Summary& a, const Summary& b) { return a.time_ns < b.time_ns; });
  const std::vector<std::string> shade_labels = plot_labels(sorted, &Summary::shade);
  const std::vector<std::string> box_labels = plot_labels(sorted, &Summary::box);
  for (size_t i = 0; i < sorted.size(); ++i) {
    const Summary& s = sorted[i];
    all << s.time_ns / 1000 << ' ' << s.shade << ' ' << s.box << ' ' << s.coverage << " \""
        << gnuplot_text(shade_labels[i]) << "\" \"" << gnuplot_text(box_labels[i]) << "\"\n";
    if (s.pareto)
      front << s.time_ns / 1000 << ' ' << s.shade << ' ' << s.box << " \"" << gnuplot_text(s.setting) << "\"\n";
  }
  std::ostringstream script;
  script << "set terminal pngcairo size 1400,700 font ',10' noenhanced\n"
         << "set output 'plot.png'\n"
         << "set multiplot layout 1,2 title '" << gnuplot_text(title) << "'\n"
         << "set grid\nset key top right\nset offsets 0, graph 0.12, 0, 0\n"
         << "set xlabel 'run time: one frame of each scene, us (median)'\n"
         << "set ylabel 'shade error, mean over pixels both cover'\n"
         << "set title 'per pixel'\n"
         << "plot 'all.dat' using 1:2 with points pt 7 ps 1 lc rgb '#4060c0' title 'setting', \\\n"
         << "  '' using 1:2:5 with labels offset 0.8,0.4 left font ',8' notitle, \\\n"
         << "  'front.dat' using 1:2 with linespoints pt 6 ps 2.2 lw 2 lc rgb '#d02020' title 'Pareto front (time, shade, coverage)'\n"
         << "set ylabel 'shade error after a 4x4 box filter, mean'\n"
         << "set title 'after a 4x4 box filter'\n"
         << "plot 'all.dat' using 1:3 with points pt 7 ps 1 lc rgb '#4060c0' title 'setting', \\\n"
         << "  '' using 1:3:6 with labels offset 0.8,0.4 left font ',8' notitle, \\\n"
         << "  'front.dat' using 1:3 with linespoints pt 6 ps 2.2 lw 2 lc rgb '#d02020' title 'Pareto front (per-pixel)'\n"
         << "unset multiplot\n";
  OutputFiles inputs;
  inputs.add(folder.path() + "/all.dat", all.str());
  inputs.add(folder.path() + "/front.dat", front.str());
  inputs.add(folder.path() + "/plot.gp", script.str());
  inputs.commit();
  run_gnuplot(folder.path(), png);
  try {
    return read_file(folder.path() + "/plot.png", kMaxPlotBytes);
  } catch (const LoadError& e) {
    throw IoError(png + ": gnuplot wrote no plot (" + e.what() + ")");
  }
}

}  // namespace mode13::app
