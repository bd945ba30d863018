namespace deckloc::app { }
