// Translation unit anchor for swan::control; real sources replace it.
namespace swan {}
