#pragma once

#include <array>
#include <span>
#include <string>
#include <vector>

#include "recognition/colour_features.h"
#include "recognition/fusion.h"
#include "recognition/geometric_features.h"
#include "recognition/sift_features.h"

namespace cogrec::recognition {

// Per-object likelihood models P(M_k | c = o_i) of the features (paper section 2.3), as
// `cogrec train` learns them. Every likelihood lies in [kLikelihoodFloor, 1], so that fusion
// never multiplies by zero; 0.5 stands for "no evidence".
inline constexpr double kLikelihoodFloor = 1e-3;

// One geometric scalar: exp(-0.5 ((x - mean) / sigma)^2), floored. Units those of the feature.
struct GaussianModel {
  double mean = 0.0;
  double sigma = 1.0;

  double Likelihood(double x) const;
};

// Reference colour clusters of an object, one set per exemplar view: an object whose sides
// differ in colour, or whose colours read differently in dim light, needs more than one. The
// distance between a measured and a reference cluster is d^2 = sum over the seven numbers of
// ((m - r) / sigma)^2, the hue difference wrapped to [-pi, pi] and the orientation difference to
// [-pi/2, pi/2]; hue and orientation are left out between two achromatic clusters, and an
// achromatic and a chromatic cluster never match. An exemplar's likelihood is the
// pixel-fraction-weighted mean over its references of exp(-0.5 d^2) to the best-matching measured
// cluster; the model's is the best exemplar's, floored; 0.5 when there is no exemplar or nothing
// was measured.
struct ColourModel {
  std::vector<std::vector<ColourCluster>> views;
  // Order of ColourCluster::AsArray(): hue [rad], saturation, scale, orientation [rad],
  // photometric ratio, pixel fraction, scattering index. Half of the first choice (0.3, 0.15,
  // 0.01, 0.5, 0.3, 0.15, 0.2): on rendered views no test scores (seeds 3 and 4, 528 views at
  // light 1 and 0.25) the factors 1, 0.8, 0.7, 0.6, 0.5 and 0.4 on all seven gave 482, 487, 491,
  // 494, 495 and 493 at posterior >= 0.9 (docs/recognition.md).
  std::array<double, ColourCluster::kCount> sigmas = {0.15, 0.075, 0.005, 0.25, 0.15, 0.075, 0.1};

  double Likelihood(const std::vector<ColourCluster>& measured) const;
  // One exemplar's likelihood, not floored.
  double ViewLikelihood(const std::vector<ColourCluster>& references,
                        const std::vector<ColourCluster>& measured) const;
};

// A bank of an object's SIFT descriptors, matched together with every other object's bank by
// SiftLikelihoods() below.
struct SiftModel {
  SiftDescriptors bank;
  // Lowe's ratio, applied when this object's bank holds a measured descriptor's nearest
  // neighbour. Lowe's own 0.8: of 0.65 / 0.7 / 0.75 / 0.8 / 0.85, the views at posterior >= 0.9
  // of the tuning views (`cogrec evaluate`, seeds 3 and 4, docs/recognition.md) were 489 / 488 /
  // 491 / 493 / 493 of 528, with the vote rates and the near range.
  double ratio = 0.8;
  // How this object's own descriptors vote (SiftVotes()): entry j is the chance that one of them
  // votes for object j of the set (set order), the last entry the chance that it votes for none.
  // Measured on the training views, each view's descriptors matched with the banks of the other
  // poses (FitSiftVoteRates()). Empty (a bank without training views, a hand-made model): the
  // object gets 0.5, no evidence either way.
  std::vector<double> vote_rates;
};

struct ObjectModel {
  std::string name;
  // Order of GeometricFeatures::AsArray().
  std::array<GaussianModel, GeometricFeatures::kCount> geometric;
  ColourModel colour;
  SiftModel sift;
};

struct ObjectModelSet {
  std::vector<ObjectModel> objects;

  std::vector<std::string> names() const;
  // The model called name, or nullptr.
  const ObjectModel* Find(const std::string& name) const;
  // False, with a message naming the object and field, when names are empty or repeated, a sigma
  // is not positive, or a SIFT setting is outside (0, 1].
  bool IsValid(std::string* error) const;
};

// What one look measured of one candidate.
struct CandidateFeatures {
  GeometricFeatures geometric;
  std::vector<ColourCluster> colour;
  SiftFeatures sift;
};

// Rows of FeatureLikelihoods::per_feature made by Likelihoods(): the nine geometric numbers, then
// colour, then SIFT.
inline constexpr int kColourFeatureRow = GeometricFeatures::kCount;
inline constexpr int kSiftFeatureRow = GeometricFeatures::kCount + 1;
inline constexpr int kFeatureRowCount = GeometricFeatures::kCount + 2;

// Distance from each query descriptor to its nearest neighbour in `bank` (L2, cv::BFMatcher;
// infinity when the bank is empty). With groups given (one per query row and one per bank row),
// bank rows of the query's own group are skipped: training matches a view's descriptors with the
// banks of the other poses only.
std::vector<float> NearestInBank(const SiftDescriptors& query, const SiftDescriptors& bank,
                                 std::span<const int> query_groups = {},
                                 std::span<const int> bank_groups = {});

// What each measured descriptor votes for: nearest[i][d] is the distance from descriptor d to its
// nearest neighbour in object i's bank (infinity where the bank is empty). Descriptor d votes for
// the object o whose bank holds its nearest neighbour, when that is closer than o's ratio times
// the nearest descriptor of any other object (Lowe's test across objects, so that descriptors
// that several objects share vote for none), and for none (-1) otherwise; every descriptor votes
// for none when fewer than two banks hold descriptors.
std::vector<int> SiftVotes(const ObjectModelSet& models,
                           const std::vector<std::vector<float>>& nearest);

// Votes per outcome: counts[j] for object j, counts[n_objects] for none; votes[d] is descriptor
// d's (SiftVotes()), keypoints_uv[d] its keypoint. Descriptors at the same keypoint position with
// the same vote count once (SIFT describes a keypoint with two dominant orientations twice).
std::vector<int> SiftVoteCounts(std::span<const int> votes,
                                std::span<const Eigen::Vector2f> keypoints_uv,
                                std::size_t n_objects);

// P(M_SIFT | c = o_i) of every object i of the set, in its order. Each measured descriptor is
// matched against every bank (cv::BFMatcher, L2) and votes (SiftVotes()); the votes are taken as
// independent draws from the object's vote_rates r_i, the part that says whether a descriptor
// votes at all weighed by w = kSiftVoteOrNoneWeight:
//   log P(votes | o_i) = sum_j votes_j log (r_ij / (1 - r_i,none))
//                        + w (voting log (1 - r_i,none) + none log r_i,none).
// How many descriptors find a match depends on the view (range, blur, light) as much as on the
// object: at full weight (w = 1, the plain product of the rates) the descriptors of a far cup that
// matched nothing favoured the objects whose own descriptors often match nothing (the boxes).
// A descriptor that the object's own bank does not hold (a side never seen in training, print
// that another object shares) is then weak evidence against it, in proportion to how often the
// object's own descriptors vote elsewhere. The likelihoods are scaled so that the most likely
// object gets 1 and floored at kLikelihoodFloor. 0.5 for every object when nothing was
// measured or fewer than two objects have a bank, and for an object without vote rates. Does
// not validate the set.
std::vector<double> SiftLikelihoods(const ObjectModelSet& models, const SiftFeatures& measured);

// w above. Chosen on 300 trials of the occlusion study drawn from seed 2 (proposed planner; the
// cup found in 243 at w = 1, 259 at 0.5, 272 at 0, with stop 23's detection table; 245 at 0.5
// with the table regenerated) with the single-object views: at 0 one of the
// 88 held-out views (a purple prism whose print the red can shares) fell to posterior 0.87,
// under the 0.9 every such view must reach; 0.5 keeps them all (docs/recognition.md, "SIFT votes
// for none").
inline constexpr double kSiftVoteOrNoneWeight = 0.5;

// P(M_k | c = o_i) of every feature k under every object model i, objects in the set's order:
// GaussianModel and ColourModel per object, SiftLikelihoods() over the set. Throws InputError
// when the set is invalid.
FeatureLikelihoods Likelihoods(const ObjectModelSet& models, const CandidateFeatures& measured);

// JSON files ({"format": "cogrec_object_models", "version": 1, "objects": [...]}). Write throws
// InputError when the set is invalid or the file cannot be written; Read throws InputError naming
// the file and the key when it cannot be read, is not such a file, has unknown or missing keys,
// or holds an invalid set.
void WriteObjectModels(const ObjectModelSet& models, const std::string& path);
ObjectModelSet ReadObjectModels(const std::string& path);

}  // namespace cogrec::recognition
