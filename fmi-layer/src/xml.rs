//! modelDescription.xml generation from the variable table.
