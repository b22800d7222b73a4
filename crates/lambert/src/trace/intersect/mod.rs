//! Ray–primitive intersection (being written).
