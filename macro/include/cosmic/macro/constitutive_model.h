#pragma once
/**
 * @file
 * The constitutive interface of the macro (Cosserat) model.
 *
 * Conventions (docs/method.md §1, §4), obeyed by every model:
 * - strain gamma (2x2, not symmetric): gamma_ij = u_i,j + eps_ij3 phi, i.e.
 *   gamma_12 = u_1,2 + phi, gamma_21 = u_2,1 - phi;
 * - curvature kappa (2): kappa_j = phi,j;
 * - force stress T (2x2): first index = force direction, second = normal (t_i = T_ij n_j);
 * - couple stress m (2): couple traction m_j n_j; phi and m counter-clockwise positive;
 * - compression negative.
 *
 * Tangent layout:
 * - dstress_dstrain[q][i][j][k][l]    = dT_ij / dgamma_kl
 * - dstress_dcurvature[q][i][j][k]    = dT_ij / dkappa_k
 * - dcouple_dstrain[q][k][i][j]       = dm_k  / dgamma_ij
 * - dcouple_dcurvature[q][k][l]       = dm_k  / dkappa_l
 *
 * A model is called once per Newton iteration with ALL quadrature points of the rank
 * (batched, so that an expensive model, e.g. one DEM sample per point, can thread or batch
 * the work). Points are numbered 0..n_points-1 by the caller; the numbering is fixed for
 * the life of the model. Each point carries history: evaluate() works on a trial state,
 * commit() accepts the trial states (converged load step), revert() throws them away
 * (rejected Newton step or load-step cutback), so a failed attempt leaves no trace.
 */
#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/point.h>
#include <deal.II/base/tensor.h>
#include <functional>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace cosmic::macro {

using dealii::Point;
using dealii::Tensor;

/// Kinematic input at all quadrature points of a rank.
struct ConstitutiveInputs {
  std::vector<Tensor<2, 2>> strain;    ///< gamma at each point
  std::vector<Tensor<1, 2>> curvature; ///< kappa at each point
  std::vector<Point<2>> position; ///< reference position of each point (for models that need it)

  void resize(std::size_t n) {
    strain.resize(n);
    curvature.resize(n);
    position.resize(n);
  }
  std::size_t size() const { return strain.size(); }
};

/// Stress response and consistent tangent at all quadrature points of a rank.
struct ConstitutiveOutputs {
  std::vector<Tensor<2, 2>> stress;             ///< T
  std::vector<Tensor<1, 2>> couple_stress;      ///< m
  std::vector<Tensor<4, 2>> dstress_dstrain;    ///< dT/dgamma
  std::vector<Tensor<3, 2>> dstress_dcurvature; ///< dT/dkappa
  std::vector<Tensor<3, 2>> dcouple_dstrain;    ///< dm/dgamma
  std::vector<Tensor<2, 2>> dcouple_dcurvature; ///< dm/dkappa

  void resize(std::size_t n) {
    stress.resize(n);
    couple_stress.resize(n);
    dstress_dstrain.resize(n);
    dstress_dcurvature.resize(n);
    dcouple_dstrain.resize(n);
    dcouple_dcurvature.resize(n);
  }
};

/// Thrown by a model that cannot answer for the given input (e.g. an REV that does not
/// reach equilibrium). The Newton solver reacts by cutting the load step back.
class ConstitutiveFailure : public std::runtime_error {
public:
  using std::runtime_error::runtime_error;
};

/// Interface of a constitutive model with per-point history (trial / commit / revert).
class ConstitutiveModel {
public:
  virtual ~ConstitutiveModel() = default;

  /// Reads the model's own parameters; called once after construction. The handler is
  /// positioned in the model's subsection (see ModelFactory::declare_parameters).
  virtual void parse_parameters(dealii::ParameterHandler& prm) = 0;

  /// Allocates the history of @p n_points points, in their initial (virgin) state.
  virtual void initialize(std::size_t n_points) = 0;
  /// The same for points at these reference positions (in their numbering); what the FE
  /// model calls. Models whose points depend on where they are (an REV cut from a specimen)
  /// override it; the default forwards to initialize(positions.size()).
  virtual void initialize(const std::vector<Point<2>>& positions) { initialize(positions.size()); }

  /// Trial evaluation of every point: fills @p out (which is resized by the caller).
  /// Must not change the committed history. May throw ConstitutiveFailure.
  virtual void evaluate(const ConstitutiveInputs& in, ConstitutiveOutputs& out) = 0;

  /// Accept the last trial state of every point as the new history.
  virtual void commit() {}
  /// Discard trial states: the next evaluate() starts from the committed history.
  virtual void revert() {}

  /// Name under which the model is registered.
  virtual std::string name() const = 0;
};

/// Registry of constitutive models, filled by COSMIC_REGISTER_CONSTITUTIVE_MODEL.
class ModelFactory {
public:
  using Creator = std::function<std::unique_ptr<ConstitutiveModel>()>;
  using Declarer = std::function<void(dealii::ParameterHandler&)>;

  struct Entry {
    std::string description;
    Creator create;
    Declarer declare;
  };

  /// Registers a model; returns true so it can initialise a static.
  static bool add(const std::string& name, const std::string& description, Creator create,
                  Declarer declare);

  /// Names of all models, separated by '|', for a Patterns::Selection.
  static std::string pattern_names();

  /// Declares `subsection Material model` with `Model` and one subsection per model.
  static void declare_parameters(dealii::ParameterHandler& prm);

  /// Creates the model selected in `subsection Material model` and parses its parameters.
  static std::unique_ptr<ConstitutiveModel> create(dealii::ParameterHandler& prm);

  /// Creates a model by name with its default parameters (for tests and tools).
  static std::unique_ptr<ConstitutiveModel> create_default(const std::string& name);

  /// Subsection name of a model: its registered name with the first letter capitalised.
  static std::string subsection_name(const std::string& name);

private:
  static std::map<std::string, Entry>& registry();
};

} // namespace cosmic::macro

/**
 * Registers @p classname under @p name. The class must provide
 * `static void declare_parameters(dealii::ParameterHandler&)` (declaring inside its own
 * subsection, which is already entered) and be default-constructible.
 * Put this inside the namespace of the model class, at the end of its .cc file.
 */
#define COSMIC_REGISTER_CONSTITUTIVE_MODEL(classname, name, description)                           \
  namespace {                                                                                      \
  [[maybe_unused]] const bool cosmic_model_registered_##classname =                                \
      ::cosmic::macro::ModelFactory::add(                                                          \
          name, description,                                                                       \
          []() -> std::unique_ptr<::cosmic::macro::ConstitutiveModel> {                            \
            return std::make_unique<classname>();                                                  \
          },                                                                                       \
          [](dealii::ParameterHandler& prm) { classname::declare_parameters(prm); });              \
  }
