#include "stability_results.h"

#include <algorithm>
#include <fstream>
#include <map>
#include <ostream>
#include <tuple>
#include <utility>

#include "experiment_output.h"

namespace softcut::experiments {
namespace {

void write_outcome_header(std::ostream& out, const std::string& prefix) {
  out << ',' << prefix << "_status," << prefix << "_steps," << prefix << "_max_abs_drift," << prefix
      << "_final_drift," << prefix << "_max_inverted," << prefix << "_mean_iterations," << prefix
      << "_max_iterations," << prefix << "_mean_step_ms";
}
void write_outcome(std::ostream& out, const RunOutcome& o) {
  out << ',' << o.status << ',' << o.steps_done << ',' << csv_number(o.max_abs_drift) << ','
      << csv_number(o.final_drift) << ',' << o.max_inverted << ',' << csv_number(o.mean_iterations) << ','
      << csv_number(o.max_iterations) << ',' << csv_number(o.mean_step_ms);
}

// A short cell for the stability maps: the verdict and its number.
std::string pcg_cell(const RunOutcome& o) {
  if (o.status == "ok") return cell(o.mean_iterations, 4);
  if (o.status == "not-converged") return "cap (" + cell(o.max_iterations, 4) + ")";
  return o.status;
}
std::string explicit_cell(const RunOutcome& o, double dt_over_critical) {
  const std::string ratio = " (" + cell(dt_over_critical, 2) + ")";
  if (o.status == "bounded") return "ok" + ratio;
  if (o.status == "unstable") return "**unstable**" + ratio;
  if (o.status == "diverged") return "**diverged@" + std::to_string(o.steps_done) + "**" + ratio;
  return o.status + ratio;
}
std::string implicit_cell(const RunOutcome& o) {
  std::string text = o.status == "ok" ? cell(o.final_drift, 2) : "**" + o.status + "**";
  if (o.max_inverted > 0) text += ", inv " + std::to_string(o.max_inverted);
  return text;
}

// The verdicts: backward Euler + CHOLMOD without failure or energy growth; PCG converged to 1e-8
// at every step; the explicit run finite with bounded energy.
struct Verdicts {
  bool backward_euler, pcg_jacobi, pcg_ic, explicit_run;
};
Verdicts verdicts(const CellResult& c) {
  return {c.backward_euler.status == "ok", c.pcg_jacobi.status == "ok", c.pcg_ic.status == "ok",
          c.explicit_run.status == "bounded"};
}
// One letter per solver that stayed stable in a cell (B, J, I, S), a dot for one that did not.
std::string verdict_letters(const CellResult& c) {
  const Verdicts v = verdicts(c);
  std::string text;
  text += v.backward_euler ? 'B' : '.';
  text += v.pcg_jacobi ? 'J' : '.';
  text += v.pcg_ic ? 'I' : '.';
  text += v.explicit_run ? 'S' : '.';
  return "`" + text + "`";
}

// Per variant: in how many grid cells each solver stayed stable.
struct StableCounts {
  int cells = 0, backward_euler = 0, pcg_jacobi = 0, pcg_ic = 0, explicit_run = 0;
};
std::vector<std::pair<std::string, StableCounts>> stable_counts(const std::vector<CutMesh>& cuts,
                                                                  const std::vector<CellResult>& cells) {
  std::vector<std::pair<std::string, StableCounts>> counts;
  for (const CutMesh& cut : cuts) {
    if (!cut.mesh) continue;
    StableCounts n;
    for (const CellResult& c : cells) {
      if (c.variant != cut.variant) continue;
      ++n.cells;
      const Verdicts v = verdicts(c);
      n.backward_euler += v.backward_euler;
      n.pcg_jacobi += v.pcg_jacobi;
      n.pcg_ic += v.pcg_ic;
      n.explicit_run += v.explicit_run;
    }
    counts.emplace_back(cut.variant, n);
  }
  return counts;
}

}  // namespace

void write_meshes_csv(const std::filesystem::path& file, const std::vector<CutMesh>& cuts) {
  std::ofstream out(file);
  out << "variant,tets,nodes,min_dihedral_deg,slivers_below_5deg,slivers_below_10deg,slivers_below_20deg,"
         "min_mean_ratio,QAR,AvgD,inverted,orphan_nodes,cut_ms,same_mesh_as,error\n";
  for (const CutMesh& cut : cuts) {
    const fem::MeshQualityReport& q = cut.quality;
    out << cut.variant << ',' << q.tets << ',' << (cut.mesh ? cut.mesh->num_nodes() : 0) << ','
        << csv_number(q.min_dihedral_deg) << ',' << q.tets_with_min_dihedral_below[0] << ','
        << q.tets_with_min_dihedral_below[1] << ',' << q.tets_with_min_dihedral_below[2] << ','
        << csv_number(q.min_mean_ratio) << ',' << csv_number(q.qar) << ',' << csv_number(q.avg_d) << ','
        << q.inverted << ',' << cut.orphan_nodes << ',' << csv_number(cut.cut_ms) << ',' << cut.same_as << ",\""
        << cut.error << "\"\n";
  }
}

void write_stability_csv(const std::filesystem::path& file, const std::vector<CellResult>& cells) {
  std::ofstream out(file);
  out << "variant,youngs_modulus,poisson_ratio,dt,lambda_max,critical_dt,dt_over_critical,condition_estimate,"
         "mass_scaled_condition";
  write_outcome_header(out, "be_cholmod");
  write_outcome_header(out, "be_pcg_jacobi");
  write_outcome_header(out, "be_pcg_ic");
  write_outcome_header(out, "symplectic_euler");
  out << '\n';
  for (const CellResult& c : cells) {
    out << c.variant << ',' << csv_number(c.config.youngs_modulus) << ',' << csv_number(c.config.poisson_ratio) << ','
        << csv_number(c.config.dt) << ',' << csv_number(c.lambda_max) << ',' << csv_number(c.critical_dt) << ','
        << csv_number(c.config.dt / c.critical_dt) << ',' << csv_number(c.backward_euler.condition_estimate) << ','
        << csv_number(1.0 + c.config.dt * c.config.dt * c.lambda_max);
    write_outcome(out, c.backward_euler);
    write_outcome(out, c.pcg_jacobi);
    write_outcome(out, c.pcg_ic);
    write_outcome(out, c.explicit_run);
    out << '\n';
  }
}

void write_summary_csv(const std::filesystem::path& file, const std::vector<CutMesh>& cuts,
                       const std::vector<CellResult>& cells) {
  std::ofstream out(file);
  out << "variant,cells,be_cholmod_stable,be_pcg_jacobi_converged,be_pcg_ic_converged,symplectic_euler_bounded\n";
  for (const auto& [variant, n] : stable_counts(cuts, cells))
    out << variant << ',' << n.cells << ',' << n.backward_euler << ',' << n.pcg_jacobi << ',' << n.pcg_ic << ','
        << n.explicit_run << '\n';
}

void write_stability_map(const std::filesystem::path& file, const std::vector<CutMesh>& cuts,
                         const std::vector<CellResult>& cells) {
  std::ofstream out(file);
  out << "# variant_index cell_index variant cell be_cholmod be_pcg_jacobi be_pcg_ic symplectic_euler\n";
  // The cells of one variant in the grid's order (E, then nu, then dt), as the driver ran them.
  std::map<std::tuple<double, double, double>, int> cell_index;
  for (const CellResult& c : cells)
    cell_index.emplace(std::tuple{c.config.youngs_modulus, c.config.poisson_ratio, c.config.dt}, 0);
  int next = 0;
  for (auto& [key, index] : cell_index) index = next++;
  int variant_index = 0;
  for (const CutMesh& cut : cuts) {
    if (!cut.mesh) continue;
    for (const CellResult& c : cells) {
      if (c.variant != cut.variant) continue;
      const Verdicts v = verdicts(c);
      out << variant_index << ' ' << cell_index.at({c.config.youngs_modulus, c.config.poisson_ratio, c.config.dt})
          << " \"" << c.variant << "\" \"E " << cell(c.config.youngs_modulus, 2) << " nu "
          << cell(c.config.poisson_ratio) << " dt " << cell(c.config.dt, 2) << "\" " << v.backward_euler << ' '
          << v.pcg_jacobi << ' ' << v.pcg_ic << ' ' << v.explicit_run << '\n';
    }
    ++variant_index;
  }
}

void write_tables(const std::filesystem::path& file, const std::vector<CutMesh>& cuts,
                  const std::vector<CellResult>& cells, int steps, int pcg_steps) {
  std::ofstream out(file);
  std::vector<std::string> variants;
  for (const CutMesh& cut : cuts)
    if (cut.mesh) variants.push_back(cut.variant);

  out << "### The cut meshes (rest shape)\n\n"
      << "| variant | tets | nodes (orphan) | min dihedral (deg) | slivers < 5 / 10 / 20 deg | min mean ratio | QAR | "
         "same mesh as |\n"
      << "|---|---|---|---|---|---|---|---|\n";
  for (const CutMesh& cut : cuts) {
    if (!cut.mesh) {
      out << "| " << cut.variant << " | cut failed: " << cut.error << " | | | | | | |\n";
      continue;
    }
    const fem::MeshQualityReport& q = cut.quality;
    out << "| " << cut.variant << " | " << q.tets << " | " << cut.mesh->num_nodes() << " (" << cut.orphan_nodes << ") | "
        << cell(q.min_dihedral_deg) << " | " << q.tets_with_min_dihedral_below[0] << " / "
        << q.tets_with_min_dihedral_below[1] << " / " << q.tets_with_min_dihedral_below[2] << " | "
        << cell(q.min_mean_ratio) << " | " << cell(q.qar) << " | " << cut.same_as << " |\n";
  }

  out << "\n### Where each solver stays stable: grid cells out of the (E, nu, dt) grid\n\n"
      << "Backward Euler + CHOLMOD: no failure, no energy growth; PCG: converged to 1e-8 at every step; "
         "symplectic Euler: finite with its energy error below the motion's energy after "
      << steps << " steps.\n\n"
      << "| variant | cells | BE + CHOLMOD | BE + pcg-jacobi | BE + pcg-ic | symplectic Euler |\n"
      << "|---|---|---|---|---|---|\n";
  for (const auto& [variant, n] : stable_counts(cuts, cells))
    out << "| " << variant << " | " << n.cells << " | " << n.backward_euler << " | " << n.pcg_jacobi << " | "
        << n.pcg_ic << " | " << n.explicit_run << " |\n";

  const auto header = [&](const std::string& title, const std::string& legend) {
    out << "\n### " << title << "\n\n" << legend << "\n\n| E (Pa) | nu | dt (s) |";
    for (const std::string& v : variants) out << ' ' << v << " |";
    out << "\n|---|---|---|";
    for (std::size_t i = 0; i < variants.size(); ++i) out << "---|";
    out << '\n';
  };
  // cells are ordered config-major, variant-minor within a config.
  std::map<std::tuple<double, double, double>, std::map<std::string, const CellResult*>> by_config;
  for (const CellResult& c : cells)
    by_config[{c.config.youngs_modulus, c.config.poisson_ratio, c.config.dt}][c.variant] = &c;
  const auto rows = [&](auto&& text_of) {
    for (const auto& [key, row] : by_config) {
      out << "| " << cell(std::get<0>(key)) << " | " << cell(std::get<1>(key)) << " | " << cell(std::get<2>(key))
          << " |";
      for (const std::string& v : variants) {
        const auto found = row.find(v);
        out << ' ' << (found == row.end() ? std::string("-") : text_of(*found->second)) << " |";
      }
      out << '\n';
    }
  };

  header("Which variant keeps which solver stable where",
         "Per grid cell and variant, a letter for each solver that stayed stable (the verdicts above): "
         "`B` backward Euler + CHOLMOD, `J` backward Euler + pcg-jacobi, `I` backward Euler + pcg-ic, "
         "`S` symplectic Euler; a dot where that solver failed. The picture stability_map.png draws the "
         "same.");
  rows([](const CellResult& c) { return verdict_letters(c); });

  out << "\n### Explicit critical step 2 / sqrt(lambda_max(M^-1 K)) [s]\n\n"
      << "Power iteration at rest, constrained dofs removed, lumped mass (independent of dt); in "
         "brackets the ratio to the uncut mesh's.\n\n| E (Pa) | nu |";
  for (const std::string& v : variants) out << ' ' << v << " |";
  out << "\n|---|---|";
  for (std::size_t i = 0; i < variants.size(); ++i) out << "---|";
  out << '\n';
  std::map<std::pair<double, double>, std::map<std::string, double>> critical_by_material;
  for (const CellResult& c : cells)
    critical_by_material[{c.config.youngs_modulus, c.config.poisson_ratio}][c.variant] = c.critical_dt;
  for (const auto& [material, row] : critical_by_material) {
    out << "| " << cell(material.first) << " | " << cell(material.second) << " |";
    const auto uncut = row.find(kUncut);
    for (const std::string& v : variants) {
      const auto found = row.find(v);
      out << ' ' << (found == row.end() ? std::string("-") : cell(found->second));
      if (found != row.end() && uncut != row.end() && v != kUncut) out << " (" << cell(found->second / uncut->second, 2) << ")";
      out << " |";
    }
    out << '\n';
  }
  header("Symplectic Euler, " + std::to_string(steps) + " steps",
         "`ok` = finite with energy error below the motion's energy; in brackets dt / critical dt.");
  rows([](const CellResult& c) { return explicit_cell(c.explicit_run, c.config.dt / c.critical_dt); });
  header("Backward Euler + CHOLMOD, " + std::to_string(steps) + " steps: final energy drift",
         "Drift relative to the motion's energy (negative: numerical dissipation); `inv n`: the most "
         "inverted tets seen in a step.");
  rows([](const CellResult& c) { return implicit_cell(c.backward_euler); });
  header("CHOLMOD condition estimate 1 / rcond of M + h^2 K (first step)",
         "CHOLMOD's cheap estimate: (max / min diagonal entry of L)^2, i.e. the ratio of extreme "
         "pivots; a lower bound of the order of the 2-norm condition number. Massless (orphan) dofs "
         "get a unit diagonal (system_matrix.h), which weighs in where a mesh has orphan nodes.");
  rows([](const CellResult& c) { return cell(c.backward_euler.condition_estimate, 2); });
  header("Mass-scaled condition 1 + h^2 lambda_max(M^-1 K)",
         "The condition number of M^-1/2 (M + h^2 K) M^-1/2 for a body whose softest mode has "
         "h^2 lambda_min << 1: what a mass-scaled (Jacobi-like) preconditioned CG sees. Unlike "
         "CHOLMOD's pivot ratio it ignores the spread of the nodal masses (tiny at slivers).");
  rows([](const CellResult& c) { return cell(1.0 + c.config.dt * c.config.dt * c.lambda_max, 2); });
  header("Backward Euler + pcg-jacobi to 1e-8: mean iterations per step (" +
             std::to_string(std::min(steps, pcg_steps)) + " steps)",
         "`cap (n)` = some step hit the iteration cap (the number of unknowns) without converging.");
  rows([](const CellResult& c) { return pcg_cell(c.pcg_jacobi); });
  header("Backward Euler + pcg-ic to 1e-8: mean iterations per step", "`breakdown` = the incomplete Cholesky "
         "factorisation or PCG met a non-positive pivot / curvature (LinearSolverError).");
  rows([](const CellResult& c) { return pcg_cell(c.pcg_ic); });
}

}  // namespace softcut::experiments
