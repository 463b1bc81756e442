#pragma once
/// \file Peer_Description.hpp
/// A Catena model as the plain PeerModel the peer engines are built from.
#include "Model_Model.hpp"
#include "Peer_Engine.hpp"

namespace catena::bench::peers {

/// The same bodies, joint frames and gravity as `m`, in Catena's body order.
/// Throws PeerUnsupported unless every joint is revolute (the benchmark models).
PeerModel describeForPeers(const model::Model& m);

}  // namespace catena::bench::peers
