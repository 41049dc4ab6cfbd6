// The elastic half-space of `surface.elasticity = "half_space"` (issue 13; docs/model.md,
// "Elastic surface") on a window of lattice sites, and the contact problem on it (internal).
//
// HalfSpaceWindow: the sites (I, J) of a rectangle of the lattice (rows I0 .. I0 + rows - 1,
// sites J0 .. J0 + columns - 1 of each), stored row-major, and the influence of each on each:
// u_t = sum_s G(t - s) P_s, with G the disc-load deflection of kernels/half_space.hpp. The
// lattice is periodic in I with period 2 (odd rows are shifted by d/2), so G depends on the
// offset (dI, dJ) and on the parity of the source's row: two tables, built once.
//
// solve_contact: the loads of a rigid body pressed into the half-space by a given rigid
// penetration h_s at each site (the body's surface below the undeformed sphere top), with the
// pressure capped at the hardness (the paper's flow threshold a_s H): the bound-constrained
// quadratic problem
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

#include "surface.hpp"

namespace wearsim {

class HalfSpaceWindow {
public:
    // `spacing` d, the composite modulus E* [Pa], the window's first row and site and its size.
    HalfSpaceWindow(double spacing, double e_star, std::int64_t first_row, std::int64_t first_site,
                    int rows, int columns);

    std::size_t size() const { return static_cast<std::size_t>(rows_) * columns_; }
    int rows() const { return rows_; }
    int columns() const { return columns_; }
    std::int64_t row_of(std::size_t k) const { return first_row_ + static_cast<std::int64_t>(k) / columns_; }
    std::int64_t site_of(std::size_t k) const { return first_site_ + static_cast<std::int64_t>(k) % columns_; }
    double x(std::size_t k) const { return lattice_.x(row_of(k)); }
    double y(std::size_t k) const { return lattice_.y(row_of(k), site_of(k)); }

    // u = G P over the window (loads outside it are taken as zero). Sums over the loaded
    // sites only: O(loaded sites x window).
    void apply(const std::vector<double>& load, std::vector<double>& deflection) const;
    // The deflection of site t under a unit load at site s.
    double influence(std::size_t target, std::size_t source) const;
    // An upper bound of the largest eigenvalue of G (its largest row sum: Gershgorin).
    double norm_bound() const { return norm_bound_; }

private:
    LatticeGeometry lattice_;
    std::int64_t first_row_, first_site_;
    int rows_, columns_;
    // table_[parity of the source's row][(dI + rows - 1) * (2 columns - 1) + dJ + columns - 1]
    std::vector<double> table_[2];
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
ContactSolution solve_contact(const HalfSpaceWindow& window, const std::vector<double>& penetration,
                              const std::vector<double>& max_load, double tolerance,
                              const std::vector<double>& start = {}, int max_iterations = 10000);

}  // namespace wearsim
