// Translation unit anchor for swan::wrist; real sources replace it.
namespace swan {}
