namespace deckloc::sim { }
