//! One test per fault the contract closed, named for what broke.
