// The elastic half-space of `surface.elasticity = "half_space"` (issue 13; docs/model.md,
// "Elastic surface") on sets of lattice sites, and the contact problem on it (internal).
//
// InfluenceTable: the deflection of site t under a unit load at site s, G(t - s), with G the
// disc-load deflection of kernels/half_space.hpp. The lattice is periodic in I with period 2
// (odd rows are shifted by d/2), so G depends on the offset (dI, dJ) and on the parity of the
// source's row: two tables, grown on demand to the largest offset asked for.
//
// Two operators u = G P over a set of sites (HalfSpaceOperator):
//  - HalfSpaceWindow, the sites of a rectangle of the lattice (rows I0 .. I0 + rows - 1, sites
//    J0 .. J0 + columns - 1), row-major: sums over the loaded sites only;
//  - ContactSetInfluence, any list of sites (a step's contacts): the dense matrix of G among
//    them, built once per set.
//
// solve_contact: the loads of a rigid body pressed into the half-space by a given rigid
// penetration h_s at each site (the body's surface below the undeformed sphere top), with the
// load capped (the paper's flow threshold a_i H): the bound-constrained quadratic problem
//     minimise 1/2 P^T G P - h^T P   subject to 0 <= P_s <= P_max,s,
// whose optimality conditions are the contact conditions: u_s = h_s where 0 < P_s < P_max (the
// sphere top on the body), u_s >= h_s where P_s = 0 (a gap), u_s <= h_s where P_s = P_max (the
// body deeper than the elastic deflection: the sphere flows by h_s - u_s). G is symmetric
// positive definite, so the problem is convex with one solution; solved by MPRGP (Dostal,
// "Optimal quadratic programming algorithms", Springer 2009, Sec. 8.2): conjugate gradients on
// the free sites, with projected expansion and proportioning steps at the bounds.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "lattice/surface.hpp"

namespace wearsim {

class InfluenceTable {
public:
    InfluenceTable(double spacing, double e_star);
    // G between sites whose rows differ by dI and sites by dJ, the source's row of `parity`;
    // the table grows to cover the offset if it does not yet.
    double operator()(std::int64_t dI, std::int64_t dJ, int parity);
    // Grows the table to cover |dI| <= rows, |dJ| <= columns.
    void cover(std::int64_t rows, std::int64_t columns);
    // Covered offsets only; entries of increasing dJ are contiguous.
    const double* entry(std::int64_t dI, std::int64_t dJ, int parity) const {
        return table_[parity].data() + static_cast<std::size_t>((dI + rows_) * (2 * columns_ + 1) +
                                                                (dJ + columns_));
    }
    double at(std::int64_t dI, std::int64_t dJ, int parity) const { return *entry(dI, dJ, parity); }
    const LatticeGeometry& lattice() const { return lattice_; }
    double e_star() const { return e_star_; }

private:
    LatticeGeometry lattice_;
    double e_star_, disc_radius_;
    std::int64_t rows_ = -1, columns_ = -1;  // covered: |dI| <= rows_, |dJ| <= columns_
    std::vector<double> table_[2];
};

// u = G P over a set of sites.
class HalfSpaceOperator {
public:
    virtual ~HalfSpaceOperator() = default;
    virtual std::size_t size() const = 0;
    virtual void apply(const std::vector<double>& load, std::vector<double>& deflection) const = 0;
    // An upper bound of the largest eigenvalue of G (its largest row sum: Gershgorin, G >= 0).
    virtual double norm_bound() const = 0;
};

class HalfSpaceWindow final : public HalfSpaceOperator {
public:
    // `spacing` d, the composite modulus E* [Pa], the window's first row and site and its size.
    HalfSpaceWindow(double spacing, double e_star, std::int64_t first_row, std::int64_t first_site,
                    int rows, int columns);

    std::size_t size() const override { return static_cast<std::size_t>(rows_) * columns_; }
    std::int64_t row_of(std::size_t k) const { return first_row_ + static_cast<std::int64_t>(k) / columns_; }
    std::int64_t site_of(std::size_t k) const { return first_site_ + static_cast<std::int64_t>(k) % columns_; }
    double x(std::size_t k) const { return table_.lattice().x(row_of(k)); }
    double y(std::size_t k) const { return table_.lattice().y(row_of(k), site_of(k)); }

    // Sums over the loaded sites only: O(loaded sites x window).
    void apply(const std::vector<double>& load, std::vector<double>& deflection) const override;
    double influence(std::size_t target, std::size_t source) const;
    double norm_bound() const override { return norm_bound_; }

private:
    InfluenceTable table_;
    std::int64_t first_row_, first_site_;
    int rows_, columns_;
    double norm_bound_ = 0;
};

class ContactSetInfluence final : public HalfSpaceOperator {
public:
    // The sites (rows[k], sites[k]), k = 0 .. n - 1.
    ContactSetInfluence(InfluenceTable& table, const std::vector<std::int64_t>& rows,
                        const std::vector<std::int64_t>& sites);
    std::size_t size() const override { return n_; }
    void apply(const std::vector<double>& load, std::vector<double>& deflection) const override;
    double norm_bound() const override { return norm_bound_; }

private:
    std::size_t n_;
    std::vector<double> matrix_;  // G, row-major n x n
    double norm_bound_ = 0;
};

// u = G P by FFT: the linear convolution of the loads with G over the bounding box of the sites,
// zero-padded to an FFT grid at least twice its size, one convolution per row parity of the
// sources (the tables differ), their sum transformed back: O(N log N) for a box of N sites,
// against O(n^2) for the dense matrix of n sites. FftConvolver holds the FFTW plans, buffers and
// the tables' spectra for one grid size, grown when a box needs more; one per step loop (FFTW's
// plans are made under a lock: its planner is not thread-safe; executing them is).
class FftConvolver {
public:
    explicit FftConvolver(InfluenceTable& table) : table_(table) {}
    ~FftConvolver();
    FftConvolver(const FftConvolver&) = delete;
    FftConvolver& operator=(const FftConvolver&) = delete;

    // Makes the grid at least (2 rows - 1) x (2 columns - 1).
    void reserve(int rows, int columns);
    // u(t) = sum_s G(t - s) P(s) over the box, row-major rows x columns: the loads of sources on
    // even rows of the lattice in `even`, on odd rows in `odd` (each rows x columns); `u` out.
    void convolve(int rows, int columns, const std::vector<double>& even,
                  const std::vector<double>& odd, std::vector<double>& u);

private:
    InfluenceTable& table_;
    int n1_ = 0, n2_ = 0;  // the grid
    double* real_ = nullptr;
    void* spectrum_[3] = {nullptr, nullptr, nullptr};  // kernel even, kernel odd, work
    void* work_ = nullptr;                             // the odd loads' spectrum
    void* forward_ = nullptr;                          // fftw_plan r2c
    void* backward_ = nullptr;                         // fftw_plan c2r
    void release();
};

class FftContactSetInfluence final : public HalfSpaceOperator {
public:
    FftContactSetInfluence(FftConvolver& fft, const std::vector<std::int64_t>& rows,
                           const std::vector<std::int64_t>& sites);
    std::size_t size() const override { return slot_.size(); }
    void apply(const std::vector<double>& load, std::vector<double>& deflection) const override;
    double norm_bound() const override { return norm_bound_; }

private:
    FftConvolver& fft_;
    int rows_ = 0, columns_ = 0;
    std::vector<std::size_t> slot_;   // the box index of each site
    std::vector<std::uint8_t> odd_;   // its row's parity
    mutable std::vector<double> even_load_, odd_load_, box_u_;
    double norm_bound_ = 0;
};

struct ContactSolution {
    std::vector<double> load;        // P_s [N]
    std::vector<double> deflection;  // u_s = (G P)_s [m]
    int iterations = 0;
    double residual = 0;  // the projected gradient's largest component at the end [m]
    bool converged = false;
};

// The loads for rigid penetrations `penetration` (h_s [m], <= 0 where the body is above the
// site) and load caps `max_load` (P_max,s [N]; +inf for none), to a projected gradient below
// `tolerance` [m] (a displacement: how far any sphere top may be from where the contact
// conditions put it). `start`, if not empty, is the initial guess (e.g. the last step's loads).
ContactSolution solve_contact(const HalfSpaceOperator& g, const std::vector<double>& penetration,
                              const std::vector<double>& max_load, double tolerance,
                              const std::vector<double>& start = {}, int max_iterations = 10000);

}  // namespace wearsim
