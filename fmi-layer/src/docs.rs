//! documentation/index.html generation from the variable table.
