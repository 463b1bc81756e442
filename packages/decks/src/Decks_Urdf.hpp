#pragma once
/// \file Decks_Urdf.hpp
/// URDF robots as deck text (Debian's liburdfdom reads the URDF): each link
/// with an inertial becomes a body, each joint a joint of the deck's Model
/// (docs/input-decks.md, "Model/Import: URDF robots"). Used by the deck
/// section Model/Import and by `catena import`.
#include <string>

namespace catena::decks {

/// Whether this build reads URDF (liburdfdom was found).
bool urdfSupported();

/// The "Bodies" and "Joints" lists of the robot in the URDF file `path`, as
/// the XML text of a ParameterList named "Model" (Teuchos' format, values
/// written with 17 digits). The root link is ground; links without mass
/// joined by fixed joints merge into their parent; URDF limits are kept as
/// each joint's "Limits" list (not enforced), URDF damping is the joint's
/// "Damping". Throws DeckError "<path>: URDF: <what>" naming the element.
std::string urdfModelXml(const std::string& path);

/// A whole deck for the URDF robot: Title, Model (with `gravity`), the
/// default time integration and output, as Teuchos XML text.
std::string urdfDeckXml(const std::string& path, const double gravity[3], const std::string& title);

}  // namespace catena::decks
