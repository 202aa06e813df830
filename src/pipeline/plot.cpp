#include "pipeline/plot.h"

#include <cmath>
#include <cstdio>
#include <sstream>
#include <vector>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/subprocess.h"
#include "core/text_fields.h"

namespace speechface::pipeline {
namespace fs = std::filesystem;

std::string gnuplot_quote(const std::string& text) {
  std::string out = "'";
  for (const char c : text) {
    if (c == '\'') out += "''";
    else if (text::is_control_character(c)) out += '?';
    else out += c;
  }
  return out + "'";
}

void plot_utterance(const SpeechFaceModel& model, const face::EvalUtterance& u, const fs::path& png) {
  const face::PcaFaceBasis& pca = model.face.pca;
  if (pca.num_components() < 3) throw Error("--plot needs a model with at least 3 components");
  const Eigen::MatrixXd recording = pca.project_frames(u.markers);
  struct Curve {
    face::Method method;
    const char* colour;
    bool bold;  // ours
  };
  const std::vector<Curve> methods{{face::Method::v, "#1f77b4", false},
                                   {face::Method::psv, "#d62728", false},
                                   {face::Method::psv_mlpg, "#2ca02c", true},
                                   {face::Method::v_mge, "#ff7f0e", true}};
  std::vector<Eigen::MatrixXd> curves;
  for (const Curve& c : methods) curves.push_back(face::synthesize(model.face.tables, u.phone, u.state, c.method));

  // gnuplot runs inside the output folder and sees only these fixed names, so the user's
  // path never enters the script; the finished PNG is renamed to its final name.
  const fs::path dir = fs::absolute(png).parent_path();
  fs::create_directories(dir);
  const std::string data_name = ".speechface-plot.dat", script_name = ".speechface-plot.gp",
                    partial_name = ".speechface-plot.partial.png";
  std::ostringstream dat;
  for (Eigen::Index t = 0; t < recording.rows(); ++t) {
    dat << static_cast<double>(t) / model.face.frame_rate;
    for (int q = 0; q < 3; ++q) {
      dat << ' ' << recording(t, q);
      for (const Eigen::MatrixXd& c : curves) dat << ' ' << (t < c.rows() ? c(t, q) : NAN);
    }
    dat << '\n';
  }
  write_file_atomic(dir / data_name, dat.str());
  std::ostringstream gp;
  gp << "set terminal pngcairo noenhanced size 1000,900 font ',10'\n"
     << "set output " << gnuplot_quote(partial_name) << "\n"
     << "set multiplot layout 3,1 title "
     << gnuplot_quote("utterance " + u.name + ": face parameters over time (decoded from the audio)") << "\n"
     << "set grid\nset key outside right\n";
  for (int q = 0; q < 3; ++q) {
    // Columns: time, then per component the recording and every method.
    const int base = 2 + q * static_cast<int>(1 + methods.size());
    gp << "set ylabel 'PCA" << q + 1 << "'\n" << (q == 2 ? "set xlabel 'time (s)'\n" : "unset xlabel\n")
       << "plot " << gnuplot_quote(data_name) << " using 1:" << base
       << " with lines lw 2 lc rgb 'black' title 'recording'";
    for (std::size_t m = 0; m < methods.size(); ++m)
      gp << ", '' using 1:" << base + 1 + static_cast<int>(m) << " with lines" << (methods[m].bold ? " lw 2" : "")
         << " lc rgb '" << methods[m].colour << "' title '" << face::to_string(methods[m].method) << "'";
    gp << "\n";
  }
  gp << "unset multiplot\nset output\n";
  write_file_atomic(dir / script_name, gp.str());
  int rc = 0;
  try {
    rc = run_program({"gnuplot", script_name}, dir);
  } catch (const Error&) {
    rc = -1;  // not installed
  }
  fs::remove(dir / data_name);
  fs::remove(dir / script_name);
  if (rc != 0) {
    fs::remove(dir / partial_name);
    throw Error("--plot: gnuplot failed (exit status " + std::to_string(rc) +
                "); is it installed? (tools/install-deps.sh installs gnuplot-nox)");
  }
  fs::rename(dir / partial_name, png);
}

}  // namespace speechface::pipeline
