//! Tools that measure skills on a live rcssserver3d: the monitor client,
//! local servers, benches and trials.
