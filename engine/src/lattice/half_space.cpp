// The elastic half-space on sets of lattice sites and its contact problem (half_space.hpp).
#include "lattice/half_space.hpp"

#include <fftw3.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstring>
#include <limits>
#include <mutex>
#include <stdexcept>

#include "wearsim/kernels/half_space.hpp"

namespace wearsim {

InfluenceTable::InfluenceTable(double spacing, double e_star)
    : lattice_(LatticeGeometry::of_spacing(spacing)), e_star_(e_star),
      disc_radius_(kernels::cell_disc_radius(spacing)) {
    if (!(spacing > 0) || !(e_star > 0))
        throw std::invalid_argument("InfluenceTable: non-positive spacing or E*");
}

void InfluenceTable::cover(std::int64_t rows, std::int64_t columns) {
    if (rows <= rows_ && columns <= columns_) return;
    // grown by half again, so that a contact patch that grows step by step rebuilds it rarely
    rows_ = std::max(rows, rows_ + rows_ / 2);
    columns_ = std::max(columns, columns_ + columns_ / 2);
    const std::int64_t width = 2 * columns_ + 1;
    for (int parity = 0; parity < 2; ++parity) {
        std::vector<double>& t = table_[parity];
        t.resize(static_cast<std::size_t>((2 * rows_ + 1) * width));
        for (std::int64_t dI = -rows_; dI <= rows_; ++dI)
            for (std::int64_t dJ = -columns_; dJ <= columns_; ++dJ) {
                // the surface's position arithmetic (surface.hpp), from site (parity, 0)
                const double dx = lattice_.x(parity + dI) - lattice_.x(parity);
                const double dy = lattice_.y(parity + dI, dJ) - lattice_.y(parity, 0);
                t[static_cast<std::size_t>((dI + rows_) * width + dJ + columns_)] =
                    kernels::disc_load_deflection(std::hypot(dx, dy), disc_radius_, e_star_);
            }
    }
}

double InfluenceTable::operator()(std::int64_t dI, std::int64_t dJ, int parity) {
    cover(std::abs(dI), std::abs(dJ));
    return at(dI, dJ, parity);
}

HalfSpaceWindow::HalfSpaceWindow(double spacing, double e_star, std::int64_t first_row,
                                 std::int64_t first_site, int rows, int columns)
    : table_(spacing, e_star), first_row_(first_row), first_site_(first_site), rows_(rows),
      columns_(columns) {
    if (rows < 1 || columns < 1) throw std::invalid_argument("HalfSpaceWindow: an empty window");
    table_.cover(rows - 1, columns - 1);
    for (int parity = 0; parity < 2; ++parity) {  // every offset's sum bounds every row sum
        double sum = 0;
        for (int dI = -(rows - 1); dI <= rows - 1; ++dI)
            for (int dJ = -(columns - 1); dJ <= columns - 1; ++dJ) sum += table_.at(dI, dJ, parity);
        norm_bound_ = std::max(norm_bound_, sum);
    }
}

double HalfSpaceWindow::influence(std::size_t target, std::size_t source) const {
    return table_.at(row_of(target) - row_of(source), site_of(target) - site_of(source),
                     static_cast<int>(row_of(source) & 1));
}

void HalfSpaceWindow::apply(const std::vector<double>& load, std::vector<double>& deflection) const {
    deflection.assign(size(), 0.0);
    for (std::size_t s = 0; s < size(); ++s) {
        const double p = load[s];
        if (p == 0.0) continue;
        const int si = static_cast<int>(s) / columns_, sj = static_cast<int>(s) % columns_;
        const int parity = static_cast<int>(row_of(s) & 1);
        for (int ti = 0; ti < rows_; ++ti) {
            // targets (ti, 0 .. columns - 1): offsets dJ = -sj .. columns - 1 - sj, contiguous
            const double* g = table_.entry(ti - si, -sj, parity);
            double* u = deflection.data() + static_cast<std::size_t>(ti) * columns_;
            for (int tj = 0; tj < columns_; ++tj) u[tj] += g[tj] * p;
        }
    }
}

ContactSetInfluence::ContactSetInfluence(InfluenceTable& table, const std::vector<std::int64_t>& rows,
                                         const std::vector<std::int64_t>& sites)
    : n_(rows.size()), matrix_(rows.size() * rows.size()) {
    if (sites.size() != n_) throw std::invalid_argument("ContactSetInfluence: rows and sites differ");
    if (n_ == 0) return;
    const auto [row_lo, row_hi] = std::minmax_element(rows.begin(), rows.end());
    const auto [site_lo, site_hi] = std::minmax_element(sites.begin(), sites.end());
    table.cover(*row_hi - *row_lo, *site_hi - *site_lo);
    for (std::size_t t = 0; t < n_; ++t) {
        double row_sum = 0;
        for (std::size_t s = 0; s < n_; ++s) {
            const double g = table.at(rows[t] - rows[s], sites[t] - sites[s],
                                      static_cast<int>(rows[s] & 1));
            matrix_[t * n_ + s] = g;
            row_sum += g;
        }
        norm_bound_ = std::max(norm_bound_, row_sum);
    }
}

void ContactSetInfluence::apply(const std::vector<double>& load, std::vector<double>& deflection) const {
    deflection.assign(n_, 0.0);
    for (std::size_t t = 0; t < n_; ++t) {
        const double* g = matrix_.data() + t * n_;
        double u = 0;
        for (std::size_t s = 0; s < n_; ++s) u += g[s] * load[s];
        deflection[t] = u;
    }
}

// ---- FFT -------------------------------------------------------------------------------------------

namespace {

std::mutex& fftw_planner_lock() {  // FFTW's planner is not thread-safe (its execute functions are)
    static std::mutex m;
    return m;
}

int fft_size(int at_least) {  // the next power of two
    int n = 1;
    while (n < at_least) n *= 2;
    return n;
}

}  // namespace

FftConvolver::~FftConvolver() { release(); }

void FftConvolver::release() {
    const std::lock_guard lock(fftw_planner_lock());
    if (forward_) fftw_destroy_plan(static_cast<fftw_plan>(forward_));
    if (backward_) fftw_destroy_plan(static_cast<fftw_plan>(backward_));
    fftw_free(real_);
    for (void*& s : spectrum_) fftw_free(s), s = nullptr;
    fftw_free(work_);
    forward_ = backward_ = work_ = nullptr;
    real_ = nullptr;
}

void FftConvolver::reserve(int rows, int columns) {
    if (2 * rows - 1 <= n1_ && 2 * columns - 1 <= n2_) return;
    const int n1 = std::max(n1_, fft_size(2 * rows - 1)), n2 = std::max(n2_, fft_size(2 * columns - 1));
    release();
    n1_ = n1;
    n2_ = n2;
    const std::size_t real = static_cast<std::size_t>(n1) * n2;
    const std::size_t complex = static_cast<std::size_t>(n1) * (n2 / 2 + 1);
    real_ = fftw_alloc_real(real);
    for (void*& s : spectrum_) s = fftw_alloc_complex(complex);
    work_ = fftw_alloc_complex(complex);
    {
        const std::lock_guard lock(fftw_planner_lock());
        forward_ = fftw_plan_dft_r2c_2d(n1, n2, real_, static_cast<fftw_complex*>(work_), FFTW_ESTIMATE);
        backward_ = fftw_plan_dft_c2r_2d(n1, n2, static_cast<fftw_complex*>(spectrum_[2]), real_,
                                         FFTW_ESTIMATE);
    }
    if (!real_ || !work_ || !forward_ || !backward_)
        throw std::runtime_error("FftConvolver: FFTW could not allocate or plan " +
                                 std::to_string(n1) + " x " + std::to_string(n2));
    // The tables' spectra: G(dI, dJ) at the grid's circular offsets (dI = i for i < n1/2, i - n1
    // above: every offset between two sites of a box of half the grid's size, once), divided
    // by the grid size, the scaling of FFTW's unnormalised inverse.
    table_.cover(n1 / 2, n2 / 2);
    const double scale = 1.0 / static_cast<double>(real);
    for (int parity = 0; parity < 2; ++parity) {
        for (int i = 0; i < n1; ++i)
            for (int j = 0; j < n2; ++j) {
                const int dI = i < n1 / 2 ? i : i - n1, dJ = j < n2 / 2 ? j : j - n2;
                real_[static_cast<std::size_t>(i) * n2 + j] = scale * table_.at(dI, dJ, parity);
            }
        fftw_execute_dft_r2c(static_cast<fftw_plan>(forward_), real_,
                             static_cast<fftw_complex*>(spectrum_[parity]));
    }
}

void FftConvolver::convolve(int rows, int columns, const std::vector<double>& even,
                            const std::vector<double>& odd, std::vector<double>& u) {
    reserve(rows, columns);
    const std::size_t real = static_cast<std::size_t>(n1_) * n2_;
    const std::size_t complex = static_cast<std::size_t>(n1_) * (n2_ / 2 + 1);
    const auto forward = [&](const std::vector<double>& load, void* out) {
        std::fill(real_, real_ + real, 0.0);
        for (int i = 0; i < rows; ++i)
            std::memcpy(real_ + static_cast<std::size_t>(i) * n2_,
                        load.data() + static_cast<std::size_t>(i) * columns,
                        sizeof(double) * static_cast<std::size_t>(columns));
        fftw_execute_dft_r2c(static_cast<fftw_plan>(forward_), real_, static_cast<fftw_complex*>(out));
    };
    forward(even, spectrum_[2]);
    forward(odd, work_);
    auto* sum = reinterpret_cast<std::complex<double>*>(spectrum_[2]);
    const auto* odd_spectrum = reinterpret_cast<const std::complex<double>*>(work_);
    const auto* k_even = reinterpret_cast<const std::complex<double>*>(spectrum_[0]);
    const auto* k_odd = reinterpret_cast<const std::complex<double>*>(spectrum_[1]);
    for (std::size_t k = 0; k < complex; ++k) sum[k] = k_even[k] * sum[k] + k_odd[k] * odd_spectrum[k];
    fftw_execute_dft_c2r(static_cast<fftw_plan>(backward_), static_cast<fftw_complex*>(spectrum_[2]), real_);
    u.resize(static_cast<std::size_t>(rows) * columns);
    for (int i = 0; i < rows; ++i)
        std::memcpy(u.data() + static_cast<std::size_t>(i) * columns,
                    real_ + static_cast<std::size_t>(i) * n2_,
                    sizeof(double) * static_cast<std::size_t>(columns));
}

FftContactSetInfluence::FftContactSetInfluence(FftConvolver& fft, const std::vector<std::int64_t>& rows,
                                               const std::vector<std::int64_t>& sites)
    : fft_(fft), slot_(rows.size()), odd_(rows.size()) {
    if (sites.size() != rows.size())
        throw std::invalid_argument("FftContactSetInfluence: rows and sites differ");
    if (rows.empty()) return;
    const auto [row_lo, row_hi] = std::minmax_element(rows.begin(), rows.end());
    const auto [site_lo, site_hi] = std::minmax_element(sites.begin(), sites.end());
    rows_ = static_cast<int>(*row_hi - *row_lo + 1);
    columns_ = static_cast<int>(*site_hi - *site_lo + 1);
    for (std::size_t k = 0; k < rows.size(); ++k) {
        slot_[k] = static_cast<std::size_t>((rows[k] - *row_lo) * columns_ + (sites[k] - *site_lo));
        odd_[k] = static_cast<std::uint8_t>(rows[k] & 1);
    }
    fft_.reserve(rows_, columns_);
    std::vector<double> ones(rows.size(), 1.0), u;
    apply(ones, u);  // G 1: every row sum (G >= 0), the Gershgorin bound
    for (const double v : u) norm_bound_ = std::max(norm_bound_, v);
}

void FftContactSetInfluence::apply(const std::vector<double>& load, std::vector<double>& deflection) const {
    const std::size_t box = static_cast<std::size_t>(rows_) * columns_;
    even_load_.assign(box, 0.0);
    odd_load_.assign(box, 0.0);
    for (std::size_t k = 0; k < slot_.size(); ++k) (odd_[k] ? odd_load_ : even_load_)[slot_[k]] = load[k];
    fft_.convolve(rows_, columns_, even_load_, odd_load_, box_u_);
    deflection.resize(slot_.size());
    for (std::size_t k = 0; k < slot_.size(); ++k) deflection[k] = box_u_[slot_[k]];
}

namespace {

double dot(const std::vector<double>& a, const std::vector<double>& b) {
    double s = 0;
    for (std::size_t i = 0; i < a.size(); ++i) s += a[i] * b[i];
    return s;
}

}  // namespace

// MPRGP (Dostal 2009, Sec. 8.2; half_space.hpp) for min 1/2 P^T G P - h^T P, 0 <= P <= P_max.
// The gradient g = G P - h is a displacement: u - h. At a site:
//  - free (0 < P < P_max): phi = g, the free gradient, beta = 0;
//  - at a bound: phi = 0, and the chopped gradient beta = min(g, 0) at P = 0, max(g, 0) at P_max
//    (the part that would move P off the bound, into the interior).
// phi + beta is the projected gradient: zero exactly at the solution. A conjugate-gradient step
// on the free sites is taken while the iterate is "proportional" (|beta|^2 <= phi_tilde . phi,
// Gamma = 1), an expansion step (the CG step cut at the first bound, then a projected gradient
// step of length alpha_bar = 1.9 / |G|) when CG would leave the box, and a proportioning step
// along beta (freeing sites from their bounds) otherwise.
ContactSolution solve_contact(const HalfSpaceOperator& window, const std::vector<double>& penetration,
                              const std::vector<double>& max_load, double tolerance,
                              const std::vector<double>& start, int max_iterations) {
    const std::size_t n = window.size();
    if (penetration.size() != n || max_load.size() != n || (!start.empty() && start.size() != n))
        throw std::invalid_argument("solve_contact: arrays of another size than the window");
    const double alpha_bar = 1.9 / window.norm_bound();
    ContactSolution r;
    std::vector<double>& x = r.load;
    x.assign(n, 0.0);
    for (std::size_t i = 0; i < n; ++i)
        x[i] = std::clamp(start.empty() ? 0.0 : start[i], 0.0, max_load[i]);
    const auto project = [&] {
        for (std::size_t i = 0; i < n; ++i) x[i] = std::clamp(x[i], 0.0, max_load[i]);
    };
    std::vector<double> g(n), phi(n), beta(n), p(n), Ap(n);
    const auto gradient = [&] {
        window.apply(x, g);
        for (std::size_t i = 0; i < n; ++i) g[i] -= penetration[i];
    };
    // phi, beta of the current x and g; returns |projected gradient|_inf
    const auto split = [&] {
        double worst = 0;
        for (std::size_t i = 0; i < n; ++i) {
            const bool at_lower = x[i] <= 0.0, at_upper = x[i] >= max_load[i];
            phi[i] = (at_lower || at_upper) ? 0.0 : g[i];
            beta[i] = at_lower ? std::min(g[i], 0.0) : at_upper ? std::max(g[i], 0.0) : 0.0;
            worst = std::max(worst, std::abs(phi[i] + beta[i]));
        }
        return worst;
    };
    // phi_tilde . phi, with phi_tilde the free gradient cut to what alpha_bar allows
    const auto proportional = [&] {
        double tilde_dot_phi = 0;
        for (std::size_t i = 0; i < n; ++i) {
            if (phi[i] == 0.0) continue;
            const double t = phi[i] > 0 ? std::min(x[i] / alpha_bar, phi[i])
                                        : std::max((x[i] - max_load[i]) / alpha_bar, phi[i]);
            tilde_dot_phi += t * phi[i];
        }
        return dot(beta, beta) <= tilde_dot_phi;
    };

    gradient();
    r.residual = split();
    p = phi;
    for (r.iterations = 0; r.iterations < max_iterations && r.residual > tolerance; ++r.iterations) {
        if (proportional()) {
            window.apply(p, Ap);
            const double pAp = dot(p, Ap);
            if (!(pAp > 0)) {  // p = 0: nothing free to move; take the projected gradient step
                for (std::size_t i = 0; i < n; ++i) x[i] -= alpha_bar * (phi[i] + beta[i]);
                project();
                gradient();
                r.residual = split();
                p = phi;
                continue;
            }
            const double alpha_cg = dot(g, p) / pAp;
            double alpha_f = std::numeric_limits<double>::infinity();  // the largest feasible step
            for (std::size_t i = 0; i < n; ++i) {
                if (p[i] > 0) alpha_f = std::min(alpha_f, x[i] / p[i]);
                else if (p[i] < 0) alpha_f = std::min(alpha_f, (x[i] - max_load[i]) / p[i]);
            }
            if (alpha_cg <= alpha_f) {  // conjugate gradient step
                for (std::size_t i = 0; i < n; ++i) {
                    x[i] -= alpha_cg * p[i];
                    g[i] -= alpha_cg * Ap[i];
                }
                r.residual = split();
                const double gamma = dot(phi, Ap) / pAp;
                for (std::size_t i = 0; i < n; ++i) p[i] = phi[i] - gamma * p[i];
            } else {  // expansion step
                for (std::size_t i = 0; i < n; ++i) {
                    x[i] -= alpha_f * p[i];
                    g[i] -= alpha_f * Ap[i];
                }
                project();  // rounding at the bound just reached
                split();
                for (std::size_t i = 0; i < n; ++i) x[i] -= alpha_bar * phi[i];
                project();
                gradient();
                r.residual = split();
                p = phi;
            }
        } else {  // proportioning step along beta
            window.apply(beta, Ap);
            const double bAb = dot(beta, Ap);
            const double alpha = dot(g, beta) / bAb;
            for (std::size_t i = 0; i < n; ++i) x[i] -= alpha * beta[i];
            project();
            gradient();
            r.residual = split();
            p = phi;
        }
    }
    r.converged = r.residual <= tolerance;
    window.apply(x, r.deflection);
    return r;
}

}  // namespace wearsim
