// The oracles a render asks (lighting/ala/shadow_oracle.h, irradiance_oracle.h), built from a
// deployed swarm with the scene's ALA settings as AlaIntegrator builds them (without the caustic
// map a scene with mirrors or glass adds to the irradiance sensors), asked for every point of an
// array in parallel (TBB), the GIL released.
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <tbb/parallel_for.h>

#include "lighting/core/sampler.h"
#include "python/src/arrays.h"
#include "python/src/handles.h"
#include "python/src/oracles.h"

namespace ala_python {

namespace {

using Points = py::array_t<float, py::array::c_style | py::array::forcecast>;

struct OracleView {
  py::object owner;  // the ala.Swarm
};

SwarmHandle& deployed(const OracleView& v) {
  SwarmHandle& h = v.owner.cast<SwarmHandle&>();
  if (!h.live().phases().done())
    throw std::runtime_error("the oracles read the deployed swarm: run sw.run() first");
  return h;
}

const lighting::AlaShadowOracle& shadowOracle(SwarmHandle& h) {
  if (!h.oracles.shadow)
    h.oracles.shadow =
        std::make_unique<lighting::AlaShadowOracle>(*h.scene, *h.swarm, h.integrator->alaSettings().oracle);
  return *h.oracles.shadow;
}

const lighting::AlaIrradianceOracle& irradianceOracle(SwarmHandle& h) {
  if (!h.oracles.irradiance) {
    const lighting::AlaSettings& s = h.integrator->alaSettings();
    auto oracle = std::make_unique<lighting::AlaIrradianceOracle>(*h.scene, *h.swarm, s.oracle);
    if (s.shadowOracle && s.sourceShadowOracle) oracle->useShadowOracle(&shadowOracle(h).uncounted());
    h.oracles.irradiance = std::move(oracle);
  }
  return *h.oracles.irradiance;
}

const lighting::Vec3* pointsOf(const Points& a, const char* what, py::ssize_t n) {
  if (a.ndim() != 2 || a.shape(1) != 3)
    throw std::invalid_argument(std::string(what) + ": expected an n x 3 array");
  if (n >= 0 && a.shape(0) != n)
    throw std::invalid_argument(std::string(what) + ": expected as many rows as points");
  return reinterpret_cast<const lighting::Vec3*>(a.data());
}

// The normals of the points' closest agents (agents lie on the surfaces), for points given alone.
std::vector<lighting::Vec3> closestAgentNormals(SwarmHandle& h, const lighting::Vec3* p, std::size_t n) {
  framework::Simulation& sim = h.swarm->simulation();
  const framework::SpatialIndex& index = sim.spatialIndex("Agent");
  auto normal = sim.population("Agent").column<lighting::Vec3>("normal");
  std::vector<lighting::Vec3> out(n, lighting::Vec3(0, 0, 1));
  tbb::parallel_for(std::size_t{0}, n, [&](std::size_t i) {
    const auto nearest = index.kNearest(p[i], 1);
    if (!nearest.empty()) out[i] = normal[nearest.front().index];
  });
  return out;
}

py::array_t<std::int8_t> shadow(const OracleView& v, const Points& points, int light,
                                std::optional<Points> normals) {
  SwarmHandle& h = deployed(v);
  const lighting::Vec3* p = pointsOf(points, "points", -1);
  const auto n = static_cast<std::size_t>(points.shape(0));
  if (light < 0 || static_cast<std::size_t>(light) >= h.scene->lights.size())
    throw std::invalid_argument("light: the scene has " + std::to_string(h.scene->lights.size()) + " lights");
  const lighting::Vec3* given = normals ? pointsOf(*normals, "normals", points.shape(0)) : nullptr;
  std::vector<std::int8_t> out(n);
  {
    py::gil_scoped_release released;
    std::vector<lighting::Vec3> own;
    if (!given) own = closestAgentNormals(h, p, n);
    const lighting::Vec3* nn = given ? given : own.data();
    const lighting::ShadowOracle& oracle = shadowOracle(h).uncounted();  // the render's counts stay its own
    tbb::parallel_for(std::size_t{0}, n, [&](std::size_t i) {
      lighting::SurfaceHit hit;
      hit.p = p[i];
      hit.ng = hit.ns = nn[i];
      out[i] = static_cast<std::int8_t>(oracle.visibility(hit, light));
    });
  }
  return ownedArray<std::int8_t>(std::move(out), {static_cast<py::ssize_t>(n)});
}

py::array_t<float> irradiance(const OracleView& v, const Points& points, const Points& normals,
                              std::uint64_t seed) {
  SwarmHandle& h = deployed(v);
  const lighting::Vec3* p = pointsOf(points, "points", -1);
  const lighting::Vec3* nn = pointsOf(normals, "normals", points.shape(0));
  const auto n = static_cast<std::size_t>(points.shape(0));
  std::vector<lighting::Rgb> out(n);
  {
    py::gil_scoped_release released;
    const lighting::AlaIrradianceOracle& oracle = irradianceOracle(h);
    tbb::parallel_for(std::size_t{0}, n, [&](std::size_t i) {
      lighting::Sampler sampler(seed, lighting::RandomDomain::Irradiance, i);
      lighting::RayCounts counts;
      out[i] = oracle.cameraIndirect(p[i], nn[i], sampler, counts);
    });
  }
  return ownedArray<float>(std::move(out), {static_cast<py::ssize_t>(n), 3});
}

}  // namespace

void defineOracles(py::module_& m) {
  py::class_<OracleView>(m, "Oracles", "The ALA oracles of a deployed swarm, asked over arrays of points.")
      .def("shadow", &shadow, py::arg("points"), py::arg("light") = 0, py::arg("normals") = py::none(),
           "The shadow oracle's answer for light `light` at each point (n x 3) on the scene's surfaces: 0 "
           "unknown "
           "(a render traces the shadow ray), 1 visible, 2 occluded (int8). normals: the surface normals (n "
           "x 3); "
           "not given: each point's closest agent's.")
      .def("irradiance", &irradiance, py::arg("points"), py::arg("normals"), py::arg("seed") = 0,
           "The indirect irradiance (RGB, n x 3 float32) the irradiance oracle answers at each point and "
           "normal: "
           "the sensors' blend, or recomputed (random numbers keyed by seed and the point's row).");
}

py::object oracleOf(py::object swarm) { return py::cast(OracleView{std::move(swarm)}); }

}  // namespace ala_python
